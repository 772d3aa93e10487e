// The translucency formulas (TECHNIQUES §1) as plain functions with no uniforms, so that tests
// can compile them alone and compare them with numpy.
#pragma once

float saturate(float x) { return clamp(x, 0.0, 1.0); }

// Thickness in world units -> ramp coordinate: 0 thin (pale orange), 1 thick (deep red).
float normalisedThickness(float thickness, float tMin, float tMax) {
    return saturate((thickness - tMin) / max(tMax - tMin, 1e-6));
}

// N.L remapped to a shifted range: (N.L + s) / (1 + s), so that light still shows a little
// past the terminator and the transition stays soft (wrap lighting, GPU Gems ch. 16).
float wrapShift(float nDotL, float s) {
    return saturate((nDotL + s) / (1.0 + s));
}

// How much transmitted light reaches the eye: strongest when the light is straight behind the
// surface as seen from the camera. V points to the camera, L from the light to the fragment.
float influence(vec3 V, vec3 L, vec3 N, float n, float s) {
    return pow(saturate(dot(V, L)), n) * wrapShift(dot(N, L), s);
}

// Light through the flesh: the ramp colour, darkened by the bones behind the surface and by
// veins on it; veins fade where the flesh is thick (t -> 1).
vec3 translucentColour(vec3 rampColour, float t, float bones, float kSkel, float vein, vec3 veinColour,
                       float kVein) {
    return rampColour * (1.0 - kSkel * saturate(bones)) * mix(vec3(1.0), veinColour, vein * (1.0 - t) * kVein);
}
