// The fullscreen triangle of fxlab/fullscreen.vert, plus the blur's six fetches: neighbouring
// taps merged in pairs (the bilinear trick), worked out once per vertex instead of per pixel.
// Taps i and i+1 (offsets 5 - i and 4 - i, times blurStep) become one fetch at their weighted
// mean offset carrying both weights; a filtered fetch between two texel centres at
// w_b / (w_a + w_b) of the way reads (w_a a + w_b b) / (w_a + w_b), so at blurStep 1 the six
// fetches equal the eleven taps exactly (tap 10 stays alone).

/// @group("Blur") @range(0, 0.5) @label("Kernel weights (11 taps)")
/// @tip("Taps -5..5 of the separable kernel; the default is a Gaussian of sigma 2.5 px summing to 1")
uniform float blurWeights[11] = float[](0.022191, 0.045589, 0.079811, 0.119065, 0.151361, 0.163966,
                                        0.151361, 0.119065, 0.079811, 0.045589, 0.022191);
/// @group("Blur") @range(0.25, 4) @label("Tap spacing (texels)")
/// @tip("Distance between taps, in texels of the half-size thickness map (0.5: one output pixel). Up to 1, both taps of a merged pair lie between the same two texel centres and the six fetches equal the eleven taps exactly; wider spacings merge pairs approximately")
uniform float blurStep = 0.5;

out vec2 v_uv;
// the six fetches as (offset in texels along the axis, weight) pairs, two per vec4 (plain
// vectors rather than an array, which HLSL-born GLSL would split into separate inputs)
flat out vec4 v_fetches01;
flat out vec4 v_fetches23;
flat out vec4 v_fetches45;

// Taps i and i + 1 as one fetch: (offset, weight).
vec2 mergedTap(int i) {
    float wa = blurWeights[i];
    float wb = blurWeights[i + 1];
    float w = wa + wb;
    float a = float(5 - i);
    float offset = w > 0.0 ? (wa * a + wb * (a - 1.0)) / w : a;
    return vec2(offset * blurStep, w);
}

void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    v_uv = p;
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
    v_fetches01 = vec4(mergedTap(0), mergedTap(2));
    v_fetches23 = vec4(mergedTap(4), mergedTap(6));
    v_fetches45 = vec4(mergedTap(8), -5.0 * blurStep, blurWeights[10]);
}
