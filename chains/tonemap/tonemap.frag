// Tone map: exposure in stops, then none (clamp) or the ACES filmic fit (Narkowicz 2015), then
// gamma. Operator "None" with exposure 0 and gamma 1 passes the image through unchanged.
uniform sampler2D u_hdr;
uniform vec2 u_resolution;

/// @range(-6, 6) @label("Exposure (stops)")
uniform float toneExposure = 0.0;
uniform int toneOperator = 1;  // @enum(None, ACES filmic) @label("Operator")
/// @range(1, 2.6) @label("Gamma") @tip("1: the output is linear (sRGB encoding left to the target)")
uniform float toneGamma = 1.0;

out vec4 fragColor;

vec3 aces(vec3 x) {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

void main() {
    vec4 hdr = texture(u_hdr, gl_FragCoord.xy / u_resolution);
    vec3 c = hdr.rgb * exp2(toneExposure);
    c = toneOperator == 1 ? aces(c) : clamp(c, 0.0, 1.0);
    c = pow(c, vec3(1.0 / toneGamma));
    fragColor = vec4(c, hdr.a);
}
