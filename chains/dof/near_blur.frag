// Near blur [talk]: 9 fetches at full size; inner 5 weigh 17, outer 4 weigh 0..16 with the
// near layer's blur factor. Pixels at depth exactly 1.0 came from the far layer, which is
// blurred already: they pass through untouched. Then the third layer, when on, goes on top.
#include "common/dof.glsl"

uniform sampler2D u_near;
uniform sampler2D u_nearDepth;
uniform sampler2D u_frontBlur;
uniform float u_cameraNear;

/// @group("Kernel") @range(0, 64) @label("Near inner weight")
uniform float nearInnerWeight = 17.0;
/// @group("Kernel") @range(0, 48) @label("Near outer weight (max)")
uniform float nearOuterWeight = 16.0;
/// @group("Kernel") @range(0.25, 4) @label("Near ring spread") @tip("Outer fetch distance in texels, x1.5")
uniform float nearSpread = 1.0;
/// @group("Layers") @label("Seam (LESS_EQUAL)") @tip("Near layer drawn with LESS_EQUAL: geometry at the split overwrites far pixels and stays sharp")
uniform bool seamLessEqual = false;
uniform bool threeLayer = false;
uniform float frontSplit = 1.5;

out vec4 fragColor;

const vec2 NEAR_OUTER[4] = vec2[4](vec2(1.5, 0.0), vec2(-1.5, 0.0), vec2(0.0, 1.5), vec2(0.0, -1.5));

void main() {
    vec2 texel = 1.0 / vec2(textureSize(u_near, 0));
    vec2 uv = gl_FragCoord.xy * texel;
    vec4 centre = texelFetch(u_near, ivec2(gl_FragCoord.xy), 0);  // exact, unlike a filtered fetch
    float d = texelFetch(u_nearDepth, ivec2(gl_FragCoord.xy), 0).r;
    vec4 colour = centre;
    if (d < 1.0) {
        float n = threeLayer ? frontSplit : u_cameraNear;
        float r = dofBlurFactor(dofLinearDepth(d, n, zSplit));
        if (r > 0.0) {
            vec4 inner = vec4(0.0);
            for (int i = 0; i < 5; ++i) inner += texture(u_near, uv + dofInner(i, r) * texel);
            vec4 outer = vec4(0.0);
            for (int i = 0; i < 4; ++i) outer += texture(u_near, uv + NEAR_OUTER[i] * nearSpread * texel);
            float wo = nearOuterWeight * r;
            colour = (nearInnerWeight * inner + wo * outer) / (5.0 * nearInnerWeight + 4.0 * wo);
        }
    }
    if (threeLayer) {
        vec4 front = texture(u_frontBlur, uv);
        if (front.a > 0.0) colour = vec4(mix(colour.rgb, front.rgb, front.a), 1.0);
    }
    fragColor = colour;
}
