// One axis of a separable 11-tap blur: out[i] = sum_k weights[k] * in[i + k - 5], edges clamped.
out vec4 fragColor;
uniform sampler2D u_src;
uniform float weights[11] = float[11](0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 last = textureSize(u_src, 0) - 1;
#if AXIS == 0
    ivec2 step = ivec2(1, 0);
#else
    ivec2 step = ivec2(0, 1);
#endif
    float sum = 0.0;
    for (int k = 0; k < 11; ++k) {
        sum += weights[k] * texelFetch(u_src, clamp(p + (k - 5) * step, ivec2(0), last), 0).r;
    }
    fragColor = vec4(sum, 0.0, 0.0, 1.0);
}
