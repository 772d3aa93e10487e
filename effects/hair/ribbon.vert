// Camera-facing ribbons (core profile promises no wide lines): each vertex is (strand, point,
// side) and takes its place from the strands pass; a hidden hair collapses outside the clip volume.
in vec3 a_position;
uniform sampler2D strands;
uniform sampler2D strandData;
uniform sampler2D colourMap;
uniform mat4 u_viewProjection;
uniform vec3 u_cameraPosition;
uniform float hairWidth = 0.007;  // @range(0.0005, 0.03) @group("Hair") @label("Width at the root")
uniform float tipWidth = 0.3;     // @range(0, 1) @group("Hair") @label("Tip width (fraction)")

out vec3 v_tangent;
out vec3 v_worldPos;
out vec3 v_colour;
out float v_t;

void main() {
    ivec2 size = textureSize(strands, 0);
    int h = int(a_position.x + 0.5), i = int(a_position.y + 0.5);
    vec4 s = h < size.y ? texelFetch(strands, ivec2(i, h), 0) : vec4(0.0);
    if (s.w < 0.5) { gl_Position = vec4(2.0, 2.0, 2.0, 1.0); v_tangent = vec3(1, 0, 0); v_worldPos = vec3(0);
                     v_colour = vec3(0); v_t = 0.0; return; }
    vec3 prev = texelFetch(strands, ivec2(max(i - 1, 0), h), 0).xyz;
    vec3 next = texelFetch(strands, ivec2(min(i + 1, size.x - 1), h), 0).xyz;
    vec3 T = normalize(next - prev + vec3(1e-7));
    vec3 toEye = normalize(u_cameraPosition - s.xyz);
    vec3 side = normalize(cross(T, toEye) + vec3(1e-7));
    float t = float(i) / float(size.x - 1);
    float width = hairWidth * mix(1.0, tipWidth, t);
    v_worldPos = s.xyz + (a_position.z - 0.5) * width * side;
    v_tangent = T;
    v_colour = texture(colourMap, texelFetch(strandData, ivec2(2, h), 0).xy).rgb;
    v_t = t;
    gl_Position = u_viewProjection * vec4(v_worldPos, 1.0);
}
