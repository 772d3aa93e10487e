// The thickness map: R = thickness of the body along each view ray (world units), G = summed
// thickness of the bones inside it. Method A's two layers become back - front here; method B's
// sum already is the thickness.
uniform sampler2D frontLayer;
uniform sampler2D backLayer;
uniform sampler2D layerSums;

/// @group("Thickness") @label("All layers (method B)")
/// @tip("On: every front face subtracted and every back face added (fp32). Off: farthest back face minus nearest front face (fp16), the talk's single-layer method")
uniform bool allLayers = false;

out vec4 fragColor;

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec2 sums = texelFetch(layerSums, px, 0).rg;
    float body = allLayers ? sums.r : texelFetch(backLayer, px, 0).r - texelFetch(frontLayer, px, 0).r;
    fragColor = vec4(body, sums.g, 0.0, 0.0);
}
