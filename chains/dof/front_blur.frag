// Third layer [talk, future work]: objects nearer than frontSplit drawn with alpha 1 over alpha 0,
// blurred with 17 fetches; the alpha is blurred too and RGB ignores alpha-0 samples, so the
// blurred edge spreads over what lies behind when near_blur composites it.
#include "common/dof.glsl"

uniform sampler2D u_front;
uniform sampler2D u_frontDepth;
uniform float u_cameraNear;

/// @group("Layers") @label("Third layer") @tip("Objects nearer than frontSplit are blurred over sharp ones")
uniform bool threeLayer = false;
/// @group("Layers") @range(0.1, 20) @log @label("Front split") @tip("Third layer: objects nearer than this")
uniform float frontSplit = 1.5;
/// @group("Kernel") @range(0.25, 8) @label("Front ring spread")
uniform float frontSpread = 2.0;

out vec4 fragColor;

const vec2 RING[12] = vec2[12](
    vec2(1.5, 1.5), vec2(-1.5, 1.5), vec2(1.5, -1.5), vec2(-1.5, -1.5),
    vec2(2.5, 0.5), vec2(2.5, -0.5), vec2(-2.5, 0.5), vec2(-2.5, -0.5),
    vec2(0.5, 2.5), vec2(-0.5, 2.5), vec2(0.5, -2.5), vec2(-0.5, -2.5));

void main() {
    vec2 texel = 1.0 / vec2(textureSize(u_front, 0));
    vec2 uv = gl_FragCoord.xy * texel;
    // the blur follows the nearest depth around (an object's blur spreads past its silhouette)
    float d = texelFetch(u_frontDepth, ivec2(gl_FragCoord.xy), 0).r;
    for (int i = 0; i < 12; ++i) d = min(d, texture(u_frontDepth, uv + RING[i] * frontSpread * texel).r);
    float r = d < 1.0 ? dofBlurFactor(dofLinearDepth(d, u_cameraNear, frontSplit)) : 1.0;
    vec4 sum = vec4(0.0);
    float weights = 0.0;
    for (int i = 0; i < 17; ++i) {
        vec2 o = i < 5 ? dofInner(i, r) : RING[i - 5] * frontSpread * r;
        float w = i < 5 ? 17.0 : 48.0 * r;
        vec4 s = texture(u_front, uv + o * texel);
        sum += vec4(s.rgb * s.a, s.a) * w;
        weights += w;
    }
    fragColor = vec4(sum.a > 0.0 ? sum.rgb / sum.a : vec3(0.0), sum.a / weights);
}
