#ifndef COMMON_GLSL
#define COMMON_GLSL
#include "noise.glsl"

vec3 tint(vec2 uv) {
    float n = hash(uv);
    return vec3(uv, n) * undefined_scale;
}
#endif
