// Spot shadow lookups: 4x4 PCF, the mean of 16 depth comparisons at offsets (i - 1.5, j - 1.5) texels
// [talk], through a sampler2DShadow (compare mode).
#ifndef IRIS_SHADOW_GLSL
#define IRIS_SHADOW_GLSL
#include "spot.glsl"

uniform sampler2DShadow shadowMap;
uniform float shadowBias = 0.0015;  // @range(0.0005, 0.005) @step(0.0001) @group("Shadows") @tip("Subtracted from the depth compared")
uniform float pcfScale = 1.0;       // @range(0.5, 3) @group("Shadows") @label("PCF tap spacing (texels)")
/// @group("Shadows") @label("PCF in 4 bilinear fetches")
/// @tip("The 16 comparisons as 4 LINEAR compare fetches at texel corners (needs the map's LINEAR filter); off: 16 taps")
uniform bool pcfBilinear = true;
uniform bool pcfEarlyOut = true;    // @group("Shadows") @tip("16 taps: skip the 12 inner taps where the 4 corner taps agree (speed)")

// The spot's clip-space position of a world point, in shadow-map uv and depth; w <= 0: behind it.
float spotShadow(mat4 spotVP, vec3 world) {
    vec4 c = spotVP * vec4(world, 1.0);
    if (c.w <= 0.0) return 1.0;
    vec3 s = c.xyz / c.w * 0.5 + 0.5;
    vec2 size = vec2(textureSize(shadowMap, 0));
    float z = s.z - shadowBias;
    if (pcfBilinear) {
        // The 16 nearest taps at X + (i - 1.5) texels fall on texels k0..k0+3 (k0 = floor(X - 1.5)).
        // A LINEAR compare fetch exactly at the corner shared by a 2x2 block weighs its four
        // comparisons 1/4 each, so four fetches at the corners k0+1 and k0+3 are those 16
        // comparisons, exactly (pcfScale 1; other spacings move the four blocks apart).
        vec2 X = s.xy * size;
        vec2 lo = floor(X - pcfScale + 0.5) / size;
        vec2 hi = floor(X + pcfScale + 0.5) / size;
        return 0.25 * (texture(shadowMap, vec3(lo, z)) + texture(shadowMap, vec3(hi.x, lo.y, z))
                     + texture(shadowMap, vec3(lo.x, hi.y, z)) + texture(shadowMap, vec3(hi, z)));
    }
    vec2 texel = pcfScale / size;
    if (pcfEarlyOut) {
        // The four corner taps first: where they agree the footprint is (almost surely) uniform,
        // and the other twelve would add nothing.
        float corners = texture(shadowMap, vec3(s.xy + vec2(-1.5, -1.5) * texel, z))
                      + texture(shadowMap, vec3(s.xy + vec2(1.5, -1.5) * texel, z))
                      + texture(shadowMap, vec3(s.xy + vec2(-1.5, 1.5) * texel, z))
                      + texture(shadowMap, vec3(s.xy + vec2(1.5, 1.5) * texel, z));
        if (corners == 0.0 || corners == 4.0) return corners * 0.25;
    }
    float sum = 0.0;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            sum += texture(shadowMap, vec3(s.xy + (vec2(i, j) - 1.5) * texel, z));
        }
    }
    return sum / 16.0;
}

// One LINEAR compare fetch (2x2 bilinear PCF): the cornea highlight's shadow, a point-sized lobe.
float spotShadowBilinear(mat4 spotVP, vec3 world) {
    vec4 c = spotVP * vec4(world, 1.0);
    if (c.w <= 0.0) return 1.0;
    vec3 s = c.xyz / c.w * 0.5 + 0.5;
    return texture(shadowMap, vec3(s.xy, s.z - shadowBias));
}
#endif
