// The suit's lighting terms (TECHNIQUES §4), free of uniforms so tests and other effects can reuse them.
#ifndef SUIT_LIGHTING_GLSL
#define SUIT_LIGHTING_GLSL

// BP(N, L, V, n) = pow(max(N.H, 0), n), H = normalize(L + V): the six evaluations of the talk.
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

// Layer 3 transparency, the "slightly modified dot(N,V)": saturate(bias + scale * (1 - N.V)^power).
// At N.V = 1 it is exactly the bias; it rises towards the rim.
float reflectionWeight(vec3 N, vec3 V, float bias, float scale, float power) {
    return clamp(bias + scale * pow(1.0 - max(dot(N, V), 0.0), power), 0.0, 1.0);
}

// Wrapped diffuse for the ordinary lighting applied after the layers: max(0, (N.L + w) / (1 + w)).
float wrappedDiffuse(vec3 N, vec3 L, float w) {
    return max(0.0, (dot(N, L) + w) / (1.0 + w));
}

// Tangent-space normal (already decoded to -1..1) to world space, its slope scaled by `bump`.
vec3 bumpedNormal(vec3 N, vec4 tangent, vec3 tn, float bump) {
    vec3 T = normalize(tangent.xyz - N * dot(N, tangent.xyz));
    vec3 B = cross(N, T) * (tangent.w < 0.0 ? -1.0 : 1.0);
    return normalize(T * (tn.x * bump) + B * (tn.y * bump) + N * tn.z);
}

#endif
