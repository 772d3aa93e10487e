// Shared lighting terms (used by lookdev; include-guarded so it can be pulled in twice).
#ifndef FXLAB_LIGHTING_GLSL
#define FXLAB_LIGHTING_GLSL

// Blinn-Phong lobe: pow(max(N.H, 0), n) with H = normalize(L + V).
float blinnPhong(vec3 N, vec3 L, vec3 V, float n) {
    return pow(max(dot(N, normalize(L + V)), 0.0), n);
}

// Wrap lighting (GPU Gems ch.16): max(0, (N.L + w) / (1 + w)).
float wrapDiffuse(vec3 N, vec3 L, float w) {
    return max(0.0, (dot(N, L) + w) / (1.0 + w));
}

// The suit's "slightly modified dot(N,V)": bias + scale * (1 - N.V)^power, saturated.
float rimFalloff(vec3 N, vec3 V, float bias, float scale, float power) {
    return clamp(bias + scale * pow(1.0 - max(dot(N, V), 0.0), power), 0.0, 1.0);
}

#endif
