// The grid of the cornea's texture-space shadows (shadow_bake.frag): eye-space (x, z) over the
// square of half-width R, the radius of the ring where the eye's iris part begins (gaze.glsl's
// partSplit()), texel centres at (i + 0.5) / size. The iris part's p never leaves it.
#ifndef IRIS_SHADOWBAKE_GLSL
#define IRIS_SHADOWBAKE_GLSL
#include "gaze.glsl"

const float SHADOW_BAKE_SIZE = 256.0;  // the shadowBake resource (effect.yaml)

float shadowBakeRadius() {
    float s = partSplit();
    return sqrt(max(1.0 - s * s, 1e-6));
}

// Eye-space (x, z) of a bake texel (gl_FragCoord of the bake pass).
vec2 shadowBakePoint(vec2 fragCoord) {
    return (fragCoord / SHADOW_BAKE_SIZE * 2.0 - 1.0) * shadowBakeRadius();
}

// The bake's texture coordinate of an eye-space point, by its (x, z).
vec2 shadowBakeUv(vec3 point, float radius) {
    return point.xz * (0.5 / radius) + 0.5;
}

#endif
