// The talk's lights [TECHNIQUES §3]: ambient + one spot (the only shadow caster) + two points, with
// wrap diffuse and a Blinn-Phong lobe. Shared by the eye and the skin so both are lit alike.
#ifndef IRIS_LIGHTS_GLSL
#define IRIS_LIGHTS_GLSL
#include "spot.glsl"

uniform vec3 ambient = vec3(0.05, 0.05, 0.06);  // @color @group("Lights")
uniform float wrap = 0.2;  // @range(0, 0.5) @group("Lights") @tip("Wrap diffuse (N.L + w) / (1 + w); 0.2 in the talk")
uniform vec3 spotColor = vec3(1.0, 0.96, 0.9);  // @color @group("Spot light")
uniform float spotIntensity = 1.6;  // @range(0, 8) @group("Spot light")
uniform float spotSoftness = 0.3;   // @range(0, 1) @group("Spot light") @tip("Fraction of the cone over which it fades")
uniform vec3 point1Position = vec3(-4.0, 0.8, 3.0);  // @range(-6, 6) @group("Point lights")
uniform vec3 point1Color = vec3(0.30, 0.36, 0.45);   // @color @group("Point lights") @tip("Cool fill")
uniform vec3 point2Position = vec3(1.5, -3.5, 3.0);  // @range(-6, 6) @group("Point lights")
uniform vec3 point2Color = vec3(0.32, 0.22, 0.16);   // @color @group("Point lights") @tip("Warm bounce from below")

float wrapDiffuse(vec3 N, vec3 L) {
    return max(0.0, (dot(N, L) + wrap) / (1.0 + wrap));
}

float blinn(vec3 N, vec3 L, vec3 V, float expo) {
    return pow(max(dot(N, normalize(L + V)), 0.0), expo);
}

// The spot's uniform terms: its axis (xyz) and the cos of the cone's outer edge (w); then the cos
// of the inner edge. Built once per vertex and handed to the fragments flat (a software rasterizer
// would otherwise take the trigonometry per pixel).
vec4 spotAxisOuter() {
    return vec4(normalize(spotTarget - spotPosition), cos(radians(spotAngle)));
}

float spotInner() {
    return cos(radians(spotAngle * (1.0 - spotSoftness))) + 1e-5;
}

// Spot radiance at a world point (cone with a soft edge), and the direction towards the spot.
vec3 spotRadiance(vec3 world, vec4 axisOuter, float inner, out vec3 L) {
    L = normalize(spotPosition - world);
    float c = dot(-L, axisOuter.xyz);
    return spotColor * spotIntensity * smoothstep(axisOuter.w, inner, c);
}
#endif
