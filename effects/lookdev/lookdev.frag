// Lookdev ball: a sphere ray-traced per pixel over a studio gradient, lit by a key light.
#include "common/lighting.glsl"
#include "common/lighting.glsl"   // twice on purpose: the include guard keeps it single

in vec2 v_uv;
out vec4 fragColor;

uniform mat4 u_viewInverse;
uniform mat4 u_projectionInverse;
uniform vec3 u_cameraPosition;
uniform float u_time;

/// @group("Surface") @label("Base colour") @tip("Diffuse albedo of the ball")
uniform vec3 baseColor = vec3(0.80, 0.32, 0.18);  // @color
uniform sampler2D albedoMap;  // @texture("textures/checker.png") @group("Surface") @label("Albedo map")
uniform float mapAmount = 0.35;  // @range(0, 1) @group("Surface") @tip("How much of the albedo map shows")
uniform float mapScale = 4.0;    // @range(1, 16) @step(1) @group("Surface")

/// @group("Specular") @range(2, 4000) @log @label("Exponent")
uniform float specExponent = 64.0;
uniform float specStrength = 0.6;  // @range(0, 2) @group("Specular")
uniform vec3 specColor = vec3(1.0, 0.95, 0.9);  // @color @group("Specular")
/// @group("Specular") @range(0, 4) @label("Specular antialiasing")
/// @tip("Widens the highlight by the normal's variation within the pixel (0: off)")
uniform float specularAA = 1.0;

/// @group("Rim") @tip("Suit layer 3 falloff: bias + scale * (1 - N.V)^power")
uniform float rimBias = 0.05;   // @range(0, 1) @group("Rim")
uniform float rimScale = 1.0;   // @range(0, 2) @group("Rim")
uniform float rimPower = 5.0;   // @range(1, 8) @group("Rim")
uniform vec3 rimColor = vec3(0.55, 0.7, 1.0);  // @color @group("Rim")

/// @group("Lights") @label("Key direction") @range(-1, 1) @tip("Towards the key light")
uniform vec3 keyDirection = vec3(-0.5, 0.7, 0.6);
uniform vec3 keyColor = vec3(1.0, 0.96, 0.9);  // @color @group("Lights")
uniform float keyIntensity = 1.2;  // @range(0, 4) @group("Lights")
uniform float wrap = 0.2;          // @range(0, 0.6) @step(0.01) @group("Lights") @tip("Wrap lighting amount")
uniform bool spin = false;         // @group("Lights") @label("Orbit the key light")

/// @enum(Lit, Normals, Diffuse, Specular, Rim) @group("Debug") @label("View")
uniform int viewMode = 0;
uniform vec3 backgroundTop = vec3(0.30, 0.33, 0.38);     // @color @group("Background")
uniform vec3 backgroundBottom = vec3(0.08, 0.08, 0.09);  // @color @group("Background")
uniform float ballRadius = 1.0;  // @hidden

vec3 background(vec3 dir) {
    return mix(backgroundBottom, backgroundTop, smoothstep(-0.3, 0.6, dir.y));
}

void main() {
    vec2 ndc = v_uv * 2.0 - 1.0;
    vec4 viewDir = u_projectionInverse * vec4(ndc, 1.0, 1.0);
    vec3 dir = normalize((u_viewInverse * vec4(viewDir.xyz / viewDir.w, 0.0)).xyz);
    vec3 ro = u_cameraPosition;

    float b = dot(ro, dir);
    float c = dot(ro, ro) - ballRadius * ballRadius;
    float disc = b * b - c;
    if (disc < 0.0) {
        fragColor = vec4(background(dir), 1.0);
        return;
    }
    float t = -b - sqrt(disc);
    vec3 P = ro + t * dir;
    vec3 N = normalize(P);
    vec3 V = -dir;

    vec3 L = normalize(keyDirection);
    if (spin) {
        float a = u_time;
        L = normalize(vec3(cos(a) * L.x - sin(a) * L.z, L.y, sin(a) * L.x + cos(a) * L.z));
    }
    vec2 uv = vec2(atan(N.z, N.x) / 6.2831853 + 0.5, acos(clamp(N.y, -1.0, 1.0)) / 3.1415927);
    vec3 albedo = mix(baseColor, baseColor * texture(albedoMap, uv * mapScale).rgb, mapAmount);

    vec3 light = keyColor * keyIntensity;
    vec3 diffuse = albedo * wrapDiffuse(N, L, wrap) * light;
    vec2 lobe = antialiasedLobe(N, specExponent, specularAA);  // the highlight widened by N's variation in the pixel
    vec3 specular = specColor * specStrength * lobe.y * blinnPhong(N, L, V, lobe.x) * light;
    float rim = rimFalloff(N, V, rimBias, rimScale, rimPower);
    vec3 lit = mix(diffuse + specular, rimColor * background(reflect(dir, N)) * 2.0, rim);

    vec3 color = lit;
    if (viewMode == 1) color = N * 0.5 + 0.5;
    else if (viewMode == 2) color = diffuse;
    else if (viewMode == 3) color = specular;
    else if (viewMode == 4) color = vec3(rim);
    fragColor = vec4(color, 1.0);
}
