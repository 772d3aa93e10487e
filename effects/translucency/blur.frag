// One axis of the separable 11x11 blur of the thickness map (R body, G bones blurred together,
// so light seems to scatter around the bones). Pass `blur_x` runs it along x, `blur_y` along y.
// The eleven taps arrive as six merged fetches from blur.vert (the bilinear trick).
uniform sampler2D source;

flat in vec4 v_fetches01;  // two (offset in texels along BLUR_AXIS, weight) pairs each
flat in vec4 v_fetches23;
flat in vec4 v_fetches45;
out vec4 fragColor;

vec2 fetch(vec2 offsetWeight, vec2 size) {
    return offsetWeight.y * texture(source, (gl_FragCoord.xy + BLUR_AXIS * offsetWeight.x) / size).rg;
}

void main() {
    vec2 size = vec2(textureSize(source, 0));
    // a convolution, as scipy.ndimage.convolve1d: weight i applies to the texel 5 - i away;
    // CLAMP_TO_EDGE repeats the border, as mode "nearest"
    vec2 sum = fetch(v_fetches01.xy, size) + fetch(v_fetches01.zw, size) + fetch(v_fetches23.xy, size)
             + fetch(v_fetches23.zw, size) + fetch(v_fetches45.xy, size) + fetch(v_fetches45.zw, size);
    fragColor = vec4(sum, 0.0, 0.0);
}
