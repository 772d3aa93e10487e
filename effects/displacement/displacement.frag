// Per-pixel displacement with distance maps (TECHNIQUES §2) beside its baselines: one pass
// traces the eye ray through a 3D distance volume (16 steps in the talk), or offsets the uv
// by parallax, or only bends the normal, or marches 1024 small steps as the reference.
#include "trace.glsl"

in vec3 v_worldPos;
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv;
out vec4 fragColor;

uniform vec3 u_cameraPosition;

// The three height fields, one layer each (bricks, rivets, rock): distance volumes stacked in
// depth, normal maps (height in alpha) and colour maps as texture arrays.
uniform sampler3D distFields;
uniform sampler2DArray normalFields;
uniform sampler2DArray colorFields;
const int FIELDS = 3;

/// @enum("Distance map", "Parallax (offset limiting)", "Normal mapping", "Brute-force march") @group("Method")
uniform int method = 0;
uniform int iterations = 16;   // @range(4, 64) @group("Method") @tip("Distance steps per ray (the talk: 16)")
/// @range(0.0, 0.25) @step(0.005) @group("Method") @label("Bump depth") @tip("Depth of the relief in tile widths")
uniform float bumpDepth = 0.06;
uniform float parallaxScale = 0.04;   // @range(0, 0.1) @step(0.001) @group("Parallax")
uniform float parallaxBias = -0.02;   // @range(-0.05, 0) @step(0.001) @group("Parallax")
uniform bool offsetLimiting = true;   // @group("Parallax") @tip("Drop the 1/V.z factor so grazing offsets stay bounded")
uniform int bruteSteps = 1024;        // @range(64, 4096) @group("Method") @label("Brute-force steps")

/// @enum(Bricks, Rivets, Rock) @group("Surface") @label("Height field")
uniform int heightField = 0;
uniform float tiling = 6.0;          // @range(1, 16) @step(1) @group("Surface") @tip("Tiles across the panel")
uniform float normalStrength = 1.0;  // @range(0, 3) @group("Surface")
uniform vec3 tint = vec3(1.0, 1.0, 1.0);  // @color @group("Surface")

/// @range(-1, 1) @group("Light") @label("Light direction") @tip("Towards the light, world space")
uniform vec3 lightDirection = vec3(-0.45, 0.55, 0.7);
uniform vec3 lightColor = vec3(1.0, 0.96, 0.9);   // @color @group("Light")
uniform float ambient = 0.18;                     // @range(0, 1) @group("Light")
uniform float specStrength = 0.35;                // @range(0, 2) @group("Light")
uniform float specExponent = 40.0;                // @range(2, 512) @log @group("Light")
uniform bool selfShadow = true;                   // @group("Light") @tip("Second trace towards the light")
uniform float shadowBias = 1.0;                   // @range(0, 4) @group("Light") @tip("Voxels a light ray may land short of the hit and still light it")
uniform float shadowSoftness = 1.5;               // @range(0.05, 6) @group("Light") @tip("Voxels over which a shadow fades")

/// @enum(Shaded, "Steps to converge", "Final depth", "Difference to brute force", "Hit uv") @group("Debug") @label("View")
uniform int debugView = 0;
uniform float diffScale = 2.0;  // @range(0.25, 8) @group("Debug") @tip("Texels shown as full red in the difference view")

const float PLANE_SIZE = 6.0;  // world units across the panel mesh (effect.yaml)

vec3 falseColor(float t) {
    t = clamp(t, 0.0, 1.0);
    return clamp(vec3(1.5 - abs(4.0 * t - 3.0), 1.5 - abs(4.0 * t - 2.0), 1.5 - abs(4.0 * t - 1.0)), 0.0, 1.0);
}

void main() {
    vec3 N = normalize(v_normal);
    vec3 T = normalize(v_tangent.xyz);
    vec3 B = cross(N, T) * v_tangent.w;
    float s = tiling / PLANE_SIZE;            // uv per world unit
    float depth = max(bumpDepth, 1e-4);
    vec3 V = normalize(v_worldPos - u_cameraPosition);   // eye ray, world space
    vec3 dirTex = vec3(dot(V, T) * s, dot(V, B) * s, dot(V, N) * s / depth);
    vec2 uv = v_uv * tiling;
    vec3 start = vec3(uv, 1.0);

    vec3 L = normalize(lightDirection);
    vec3 toLight = vec3(dot(L, T) * s, dot(L, B) * s, dot(L, N) * s / depth);
    int steps = 0;
    vec3 hit = start;
    vec3 brute = start;
    float shadow = 1.0;
    int field = clamp(heightField, 0, FIELDS - 1);
    vec4 lay = volumeLayer(distFields, field, FIELDS);
    vec3 offset = traceOffset(distFields, dirTex, lay);
    if (debugView == 3 || method == 3) brute = traceBrute(distFields, start, offset, bruteSteps, lay);
    if (method == 0) {
        hit = traceDistance(distFields, start, offset, iterations, lay, steps);
    } else if (method == 3) {
        hit = brute;
    } else if (method == 1) {
        vec3 toEye = -vec3(dot(V, T), dot(V, B), dot(V, N));
        float h = texture(normalFields, vec3(uv, float(field))).a;
        vec2 shift = (h * parallaxScale + parallaxBias) * (offsetLimiting ? toEye.xy : toEye.xy / max(toEye.z, 0.05));
        hit = vec3(uv + shift, h);
    }
    if (selfShadow && (method == 0 || method == 3))
        shadow = traceShadow(distFields, hit, toLight, iterations, shadowBias, shadowSoftness, lay);

    // Colour and normal maps at the hit, filtered with the derivatives of the unperturbed uv:
    // the hit uv jumps at occlusion edges, its derivatives would pick a blurry mip level there.
    vec2 dx = dFdx(uv);
    vec2 dy = dFdy(uv);
    vec4 nm = textureGrad(normalFields, vec3(hit.xy, float(field)), dx, dy);
    vec4 albedo = textureGrad(colorFields, vec3(hit.xy, float(field)), dx, dy);
    vec3 nt = nm.rgb * 2.0 - 1.0;
    nt.xy *= normalStrength;
    vec3 n = normalize(T * nt.x + B * nt.y + N * nt.z);

    float diffuse = max(dot(n, L), 0.0) * shadow;
    vec3 H = normalize(L - V);
    float spec = pow(max(dot(n, H), 0.0), specExponent) * specStrength * shadow;
    vec3 color = albedo.rgb * tint * (ambient + diffuse * lightColor) + spec * lightColor;

    vec3 size = vec3(textureSize(distFields, 0));
    if (debugView == 1) color = falseColor(float(steps) / float(max(iterations, 1)));
    else if (debugView == 2) color = vec3(1.0 - hit.z);
    else if (debugView == 3) color = falseColor(length((hit.xy - brute.xy) * size.xy) / diffScale);
    else if (debugView == 4) color = vec3(fract(hit.xy), hit.z);
    fragColor = vec4(color, 1.0);
}
