// Camera-facing ribbons (core profile promises no wide lines): each vertex is (strand, point,
// side) and takes its place from the strands pass; a hidden hair collapses outside the clip volume.
// With LIGHT_VIEW the ribbons face the light and land in its orthographic view, one shadow-map
// texel wide, for the opacity shadow map pass.
#include "common/light.glsl"
#include "common/osm.glsl"

in vec3 a_position;
uniform sampler2D strands;  // @group("Bound textures")
uniform sampler2D strandData;  // @group("Bound textures")
uniform sampler2D colourMap;  // @group("Bound textures")
uniform mat4 u_viewProjection;
uniform vec3 u_cameraPosition;
uniform vec2 u_resolution;
uniform float hairWidth = 0.007;  // @range(0.0005, 0.03) @group("Hair") @label("Width at the root")
uniform float tipWidth = 0.3;     // @range(0, 1) @group("Hair") @label("Tip width (fraction)")
uniform mat4 u_projection;
// Ribbons thinner than this on screen are widened to it and made that much less opaque: their
// alpha is the pixel coverage of the true strand, which alpha to coverage turns into MSAA samples.
uniform float minPixels = 1.0;    // @range(0.25, 4) @group("Hair") @label("Minimum width (pixels)")

out vec3 v_tangent;
out vec3 v_worldPos;
out vec3 v_colour;
out float v_t;
out float v_lightDepth;
out float v_alpha;  // coverage of the true strand width within the drawn ribbon

void main() {
    ivec2 size = textureSize(strands, 0);
    int h = int(a_position.x + 0.5), i = int(a_position.y + 0.5);
    vec4 s = h < size.y ? texelFetch(strands, ivec2(i, h), 0) : vec4(0.0);
    if (s.w < 0.5) { gl_Position = vec4(2.0, 2.0, 2.0, 1.0); v_tangent = vec3(1, 0, 0); v_worldPos = vec3(0);
                     v_colour = vec3(0); v_t = 0.0; v_lightDepth = 0.0; v_alpha = 0.0; return; }
    vec3 prev = texelFetch(strands, ivec2(max(i - 1, 0), h), 0).xyz;
    vec3 next = texelFetch(strands, ivec2(min(i + 1, size.x - 1), h), 0).xyz;
    vec3 T = normalize(next - prev + vec3(1e-7));
    float t = float(i) / float(size.x - 1);
#ifdef LIGHT_VIEW
    vec3 toEye = normalize(lightDir);
    float width = 2.0 * shadowExtent / u_resolution.x;
    v_alpha = 1.0;
#else
    vec3 toEye = normalize(u_cameraPosition - s.xyz);
    float strand = hairWidth * mix(1.0, tipWidth, t);  // the true width, tapering to the tip
    // world units per pixel at this point's depth (perspective or orthographic)
    float perPixel = 2.0 * max((u_viewProjection * vec4(s.xyz, 1.0)).w, 1e-4) / (u_resolution.y * u_projection[1][1]);
    float width = max(strand, minPixels * perPixel);
    v_alpha = strand / width;
#endif
    vec3 side = normalize(cross(T, toEye) + vec3(1e-7));
    v_worldPos = s.xyz + (a_position.z - 0.5) * width * side;
    v_tangent = T;
    v_colour = texture(colourMap, texelFetch(strandData, ivec2(2, h), 0).xy).rgb;
    v_t = t;
    vec3 l = lightSpace(v_worldPos, lightDir);
    v_lightDepth = l.z;
#ifdef LIGHT_VIEW
    gl_Position = vec4(l.xy, 2.0 * l.z - 1.0, 1.0);
#else
    gl_Position = u_viewProjection * vec4(v_worldPos, 1.0);
#endif
}
