// The scene's lights: two point lights in the room and a light the character carries.
// Shared by the radiance, room, character and lamp passes so that every pass sees one set.
#ifndef INDIRECT_LIGHTS_GLSL
#define INDIRECT_LIGHTS_GLSL

/// @group("Lights") @label("Light 1 position") @range(-3, 3)
uniform vec3 light0Pos = vec3(-1.3, 2.6, 1.6);
uniform vec3 light0Color = vec3(1.0, 0.9, 0.78);  // @color @group("Lights") @label("Light 1 colour")
uniform float light0Intensity = 1.4;  // @range(0, 8) @group("Lights") @label("Light 1 intensity")
/// @group("Lights") @label("Light 2 position") @range(-3, 3)
uniform vec3 light1Pos = vec3(-1.5, 2.3, -1.9);
uniform vec3 light1Color = vec3(0.62, 0.74, 1.0);  // @color @group("Lights") @label("Light 2 colour")
uniform float light1Intensity = 0.8;  // @range(0, 8) @group("Lights") @label("Light 2 intensity")
/// @group("Carried light") @label("Position") @range(-3, 3)
/// @tip("The light the character holds; its soft shadow is drawn from here into the cube's alpha")
uniform vec3 carriedPos = vec3(-0.5, 0.85, 0.22);
uniform vec3 carriedColor = vec3(1.0, 0.72, 0.42);  // @color @group("Carried light") @label("Colour")
uniform float carriedIntensity = 2.0;  // @range(0, 8) @group("Carried light") @label("Intensity")
/// @group("Lights") @range(0.5, 10) @label("Falloff distance")
/// @tip("Distance at which a light's power has halved: 1 / (1 + (d / r)^2)")
uniform float lightRange = 3.0;

// Diffuse N.L contribution of one point light, with a smooth inverse-square falloff.
vec3 pointDiffuse(vec3 pos, vec3 color, vec3 P, vec3 N) {
    vec3 L = pos - P;
    float d = length(L);
    float falloff = 1.0 / (1.0 + (d * d) / (lightRange * lightRange));
    return color * max(dot(N, L / max(d, 1e-5)), 0.0) * falloff;
}

// Blinn-Phong highlight of one point light (N.L-weighted so it never shows on the dark side).
vec3 pointSpecular(vec3 pos, vec3 color, vec3 P, vec3 N, vec3 V, float exponent) {
    vec3 L = normalize(pos - P);
    float d = length(pos - P);
    float falloff = 1.0 / (1.0 + (d * d) / (lightRange * lightRange));
    vec3 H = normalize(L + V);
    return color * pow(max(dot(N, H), 0.0), exponent) * max(dot(N, L), 0.0) * falloff;
}

vec3 light0() { return light0Color * light0Intensity; }
vec3 light1() { return light1Color * light1Intensity; }
vec3 carried() { return carriedColor * carriedIntensity; }

// The two room lights: all the radiance cube's simplified shader uses [talk].
vec3 roomLightsDiffuse(vec3 P, vec3 N) {
    return pointDiffuse(light0Pos, light0(), P, N) + pointDiffuse(light1Pos, light1(), P, N);
}

#endif
