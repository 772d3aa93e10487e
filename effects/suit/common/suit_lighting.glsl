// The suit's lighting terms (TECHNIQUES §4), free of uniforms so tests and other effects can reuse them.
#ifndef SUIT_LIGHTING_GLSL
#define SUIT_LIGHTING_GLSL

// BP(N, L, V, n) = pow(max(N.H, 0), n), H = normalize(L + V): the six evaluations of the talk.
float blinnPhong(vec3 N, vec3 L, vec3 V, float n) {
    return pow(max(dot(N, normalize(L + V)), 0.0), n);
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
