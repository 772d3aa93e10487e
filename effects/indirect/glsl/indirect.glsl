// Looking up the blurred cube (TECHNIQUES §5, §7 soft): indirect diffuse light for the
// character and the carried light's soft shadow for the room.
#ifndef INDIRECT_LOOKUP_GLSL
#define INDIRECT_LOOKUP_GLSL

/// @group("Cube") @label("Cube centre") @range(-2, 2)
/// @tip("Where the radiance cube is rendered from and what the lookup bends around: the character's belly")
uniform vec3 cubeCentre = vec3(0.0, 1.0, 0.0);

// sample_vec = N + C (P - centre) [talk]: neither vector is normalised, so points far from the
// centre bend the lookup towards their side of the room (Bjorke's localized reflections).
vec3 indirectSampleVector(vec3 N, vec3 P, vec3 centre, float C) {
    return N + C * (P - centre);
}

vec3 indirectDiffuse(samplerCube irradiance, vec3 N, vec3 P, vec3 centre, float C) {
    return texture(irradiance, indirectSampleVector(N, P, centre, C)).rgb;
}

// The character was drawn into the cube's alpha from the light (alpha 1 = lit, 0 = behind the
// character), so the direction from the light to the receiver reads its blurred shadow.
float softShadow(samplerCube irradiance, vec3 P, vec3 lightPos) {
    return texture(irradiance, P - lightPos).a;
}

#endif
