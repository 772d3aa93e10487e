// Far blur [talk]: 17 fetches at the far layer's size. Inner 5 fetches weigh 17 always; the
// outer 12 weigh 0..48 with the blur factor of the far layer's depth, which acts like a kernel
// whose size grows with the distance from focus.
#include "common/dof.glsl"

uniform sampler2D u_far;
uniform sampler2D u_farDepth;
uniform float u_cameraFar;

/// @group("Kernel") @range(0, 64) @label("Far inner weight")
uniform float farInnerWeight = 17.0;
/// @group("Kernel") @range(0, 96) @label("Far outer weight (max)") @tip("The outer ring weighs 0..this with the blur factor")
uniform float farOuterWeight = 48.0;
/// @group("Kernel") @range(0.25, 4) @label("Far ring spread") @tip("Outer ring radius in far-layer texels, x1")
uniform float farSpread = 1.0;

out vec4 fragColor;

const vec2 FAR_OUTER[12] = vec2[12](
    vec2(1.5, 1.5), vec2(-1.5, 1.5), vec2(1.5, -1.5), vec2(-1.5, -1.5),
    vec2(2.5, 0.5), vec2(2.5, -0.5), vec2(-2.5, 0.5), vec2(-2.5, -0.5),
    vec2(0.5, 2.5), vec2(-0.5, 2.5), vec2(0.5, -2.5), vec2(-0.5, -2.5));

void main() {
    vec2 size = vec2(textureSize(u_far, 0));
    vec2 texel = 1.0 / size;
    vec2 uv = gl_FragCoord.xy * texel;
    vec4 centre = texelFetch(u_far, ivec2(gl_FragCoord.xy), 0);  // exact, unlike a filtered fetch
    float d = texelFetch(u_farDepth, ivec2(gl_FragCoord.xy), 0).r;
    float r = dofBlurFactor(dofLinearDepth(d, zSplit, u_cameraFar));
    if (r <= 0.0) {  // radius 0: the layer itself, bit for bit
        fragColor = centre;
        return;
    }
    vec4 inner = vec4(0.0);
    for (int i = 0; i < 5; ++i) inner += texture(u_far, uv + dofInner(i, r) * texel);
    vec4 outer = vec4(0.0);
    for (int i = 0; i < 12; ++i) outer += texture(u_far, uv + FAR_OUTER[i] * farSpread * texel);
    float wo = farOuterWeight * r;
    fragColor = (farInnerWeight * inner + wo * outer) / (5.0 * farInnerWeight + 12.0 * wo);
}
