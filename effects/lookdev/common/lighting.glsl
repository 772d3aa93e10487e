// Shared lighting terms (used by lookdev; include-guarded so it can be pulled in twice).
#ifndef FXLAB_LIGHTING_GLSL
#define FXLAB_LIGHTING_GLSL

// Blinn-Phong lobe: pow(max(N.H, 0), n) with H = normalize(L + V).
float blinnPhong(vec3 N, vec3 L, vec3 V, float n) {
    return pow(max(dot(N, normalize(L + V)), 0.0), n);
}

// Specular antialiasing (Kaplanyan and Hoffman 2016, after Toksvig): a normal that varies within
// a pixel widens the lobe the pixel sees. The Blinn-Phong exponent n is read as a roughness,
// alpha^2 = 2 / (n + 2); the screen-space derivatives of N give the normal's variance over the
// pixel, sigma^2 = (|dN/dx|^2 + |dN/dy|^2) / 8, and alpha^2 grows by min(2 strength sigma^2, 0.18).
// Returns (n', (n' + 2) / (n + 2)): the widened exponent, and the factor that keeps the
// unnormalised lobe's energy, so the pixel gets the mean of its highlight instead of a sparkle.
// strength 0 returns (n, 1).
vec2 antialiasedLobe(vec3 N, float n, float strength) {
    vec3 dx = dFdx(N), dy = dFdy(N);
    float a2 = min(2.0 / (n + 2.0) + min(strength * 0.25 * (dot(dx, dx) + dot(dy, dy)), 0.18), 1.0);
    float widened = max(2.0 / a2 - 2.0, 0.0);
    return vec2(widened, (widened + 2.0) / (n + 2.0));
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
