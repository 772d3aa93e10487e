// Spot shadow lookups: 4x4 PCF, the mean of 16 depth comparisons at offsets (i - 1.5, j - 1.5) texels
// [talk], through a sampler2DShadow (compare mode; LINEAR filtering makes each tap bilinear).
#ifndef IRIS_SHADOW_GLSL
#define IRIS_SHADOW_GLSL
#include "spot.glsl"

uniform sampler2DShadow shadowMap;
uniform float shadowBias = 0.0015;  // @range(0.0005, 0.005) @step(0.0001) @group("Shadows") @tip("Subtracted from the depth compared")
uniform float pcfScale = 1.0;       // @range(0.5, 3) @group("Shadows") @label("PCF tap spacing (texels)")
uniform bool pcfEarlyOut = true;    // @group("Shadows") @tip("Skip the 12 inner taps where the 4 corner taps agree (speed)")

float spotShadow(mat4 spotVP, vec3 world) {
    vec4 c = spotVP * vec4(world, 1.0);
    if (c.w <= 0.0) return 1.0;
    vec3 s = c.xyz / c.w * 0.5 + 0.5;
    vec2 texel = pcfScale / vec2(textureSize(shadowMap, 0));
    if (pcfEarlyOut) {
        // The four corner taps first: where they agree the footprint is (almost surely) uniform,
        // and the other twelve would add nothing. Halves the cost away from shadow edges.
        float corners = texture(shadowMap, vec3(s.xy + vec2(-1.5, -1.5) * texel, s.z - shadowBias))
                      + texture(shadowMap, vec3(s.xy + vec2(1.5, -1.5) * texel, s.z - shadowBias))
                      + texture(shadowMap, vec3(s.xy + vec2(-1.5, 1.5) * texel, s.z - shadowBias))
                      + texture(shadowMap, vec3(s.xy + vec2(1.5, 1.5) * texel, s.z - shadowBias));
        if (corners == 0.0 || corners == 4.0) return corners * 0.25;
    }
    float sum = 0.0;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            sum += texture(shadowMap, vec3(s.xy + (vec2(i, j) - 1.5) * texel, s.z - shadowBias));
        }
    }
    return sum / 16.0;
}
#endif
