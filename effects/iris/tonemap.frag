// HDR to display: exposure, a filmic curve (the eye's x6 highlights roll off instead of clipping)
// and the sRGB transfer curve. Debug views pass through unchanged.
#include "glsl/debug.glsl"

in vec2 v_uv;
out vec4 fragColor;

uniform sampler2D hdrImage;
uniform float exposure = 0.0;  // @range(-4, 4) @group("Tone map") @label("Exposure (EV)")
uniform int toneCurve = 0;     // @enum(ACES, Reinhard, Clamp) @group("Tone map")

vec3 aces(vec3 x) {  // Narkowicz's fit of the ACES film curve, per channel
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 srgb(vec3 c) {
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}

void main() {
    vec3 hdr = texture(hdrImage, v_uv).rgb;
    if (debugView != 0) {
        fragColor = vec4(hdr, 1.0);
        return;
    }
    vec3 c = max(hdr, 0.0) * exp2(exposure);
    if (toneCurve == 0) c = aces(c);
    else if (toneCurve == 1) c = c / (1.0 + c);
    else c = clamp(c, 0.0, 1.0);
    fragColor = vec4(srgb(c), 1.0);
}
