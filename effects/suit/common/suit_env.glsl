// What the background and the suit share: the static environment cube and the output curve.
#ifndef SUIT_ENV_GLSL
#define SUIT_ENV_GLSL

uniform samplerCube envMap;  // @group("Layer 3") @label("Environment") @tip("Static HDR cube: reflections and background")
/// @group("Layer 3") @range(0, 4) @label("Environment exposure")
/// @tip("Scales the cube for both the reflection and the background")
uniform float envExposure = 1.0;
uniform float exposure = 1.0;  // @group("View") @range(0, 4) @tip("Linear gain before the filmic curve")

// Narkowicz's fitted ACES curve: keeps HDR reflections of the soft boxes from clipping flat.
vec3 filmic(vec3 x) {
    x = max(x, vec3(0.0));
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

#endif
