// HDR to display: exposure, a filmic curve (the eye's x6 highlights roll off instead of clipping)
// and the sRGB transfer curve. The face and the eye apply it as they draw (a second colour
// attachment), so no full-screen pass re-reads the HDR target.
#ifndef IRIS_TONEMAP_GLSL
#define IRIS_TONEMAP_GLSL
#include "debug.glsl"

uniform float exposure = 0.0;  // @range(-4, 4) @group("Tone map") @label("Exposure (EV)")
uniform int toneCurve = 0;     // @enum(ACES, Reinhard, Clamp) @group("Tone map")

vec3 aces(vec3 x) {  // Narkowicz's fit of the ACES film curve, per channel
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

// The sRGB curve above its linear toe, 1.055 c^(1/2.4) - 0.055, as a quartic in c^(1/4): within
// 0.06/255 of it on [0.0031308, 1] (least squares fit), two square roots instead of a pow per
// channel, which a software rasterizer evaluates as log2 + exp2.
vec3 srgb(vec3 c) {
    vec3 t = sqrt(sqrt(c));
    vec3 hi = (((0.0655275 * t - 0.29348304) * t + 1.08282037) * t + 0.21195401) * t - 0.06679921;
    return mix(c * 12.92, hi, step(0.0031308, c));
}

// Debug views pass through unchanged.
vec4 toneMap(vec3 hdr) {
    if (debugView != 0) return vec4(hdr, 1.0);
    vec3 c = max(hdr, 0.0) * exp2(exposure);
    if (toneCurve == 0) c = aces(c);
    else if (toneCurve == 1) c = c / (1.0 + c);
    else c = clamp(c, 0.0, 1.0);
    return vec4(srgb(c), 1.0);
}
#endif
