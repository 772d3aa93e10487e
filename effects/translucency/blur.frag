// One axis of the separable 11x11 blur of the thickness map (R body, G bones blurred together,
// so light seems to scatter around the bones). Pass `blur_x` runs it along x, `blur_y` along y.
uniform sampler2D source;

/// @group("Blur") @range(0, 0.5) @label("Kernel weights (11 taps)")
/// @tip("Taps -5..5 of the separable kernel; the default is a Gaussian of sigma 2.5 px summing to 1")
uniform float blurWeights[11] = float[](0.022191, 0.045589, 0.079811, 0.119065, 0.151361, 0.163966,
                                        0.151361, 0.119065, 0.079811, 0.045589, 0.022191);
/// @group("Blur") @range(0.25, 4) @label("Tap spacing (texels)")
/// @tip("Distance between taps; 1 samples texel centres exactly")
uniform float blurStep = 1.0;

out vec4 fragColor;

void main() {
    vec2 size = vec2(textureSize(source, 0));
    vec2 sum = vec2(0.0);
    for (int i = 0; i < 11; ++i) {
        // a convolution, as scipy.ndimage.convolve1d: weight i applies to the texel 5 - i away
        vec2 at = gl_FragCoord.xy + BLUR_AXIS * (float(5 - i) * blurStep);
        sum += blurWeights[i] * texture(source, at / size).rg;  // CLAMP_TO_EDGE repeats the border
    }
    fragColor = vec4(sum, 0.0, 0.0);
}
