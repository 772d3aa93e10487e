// The shadow lookups of every method, shared by the scene and the oracle tests.
#ifndef OMNI_LOOKUP_GLSL
#define OMNI_LOOKUP_GLSL
#include "omni.glsl"

uniform sampler2D u_atlas;          // @hidden bound by the graph: the virtual cube's depth atlas (raw depth)
uniform samplerCube u_ind16;        // @hidden bound by the graph: indirection cube, RG16F
uniform samplerCube u_ind32;        // @hidden bound by the graph: indirection cube, RG32F
uniform samplerCubeShadow u_cube;   // @hidden bound by the graph: the real depth cube

/// @enum(RG16F cube, RG32F cube, Exact in shader) @group("Atlas") @label("Indirection")
/// @tip("How a direction finds its atlas (u, v): the talk's 16-bit cube, a 32-bit cube, or face and a, b computed here")
uniform int indirection = 0;
/// @enum(1 tap, 4 taps, 16 taps) @group("Shadow") @label("PCF")
uniform int pcf = 1;
/// @group("Shadow") @range(0, 0.002) @step(0.00001) @label("Depth bias")
/// @tip("Subtracted from d_ref before the compare (window depth units)")
uniform float shadowBias = 0.00002;

// Where the virtual cube reads for the vector L from the light to the receiver.
vec2 virtualUV(vec3 L) {
    if (indirection == 2) return exactAtlasUV(L, atlasFactor);
    return indirection == 1 ? texture(u_ind32, L).rg : texture(u_ind16, L).rg;
}

float virtualShadow(sampler2D atlas, vec3 L) {
    return atlasShadow(atlas, virtualUV(L), depthRef(L) - shadowBias, pcf);
}

float realShadow(samplerCubeShadow cube, vec3 L) {
    return cubeShadow(cube, L, depthRef(L) - shadowBias, pcf);
}

#endif
