#version 330 core
#define GAIN 2.0
#define BREAK_NOISE 1
#line 2 0
// Fixture for tests/unit/test_shader_errors.py: the logs next to this folder were captured
// from Mesa for exactly this source tree; edit it only together with a re-capture.
#line 100001 1
#ifndef COMMON_GLSL
#define COMMON_GLSL
#line 200001 2

// a syntax error on line 5 when BREAK_NOISE is defined
float hash(vec2 p) {
#ifdef BREAK_NOISE
    return fract(dot(p, vec2(0.1, 0.2))) oops;
#endif
    return fract(dot(p, vec2(0.1, 0.2)));
}
#line 100004 1

vec3 tint(vec2 uv) {
    float n = hash(uv);
    return vec3(uv, n) * undefined_scale;
}
#endif
#line 5 0
out vec4 fragColor;
in vec2 v_uv;

void main() {
    float unset;
    vec3 c = tint(v_uv) * unset;
    fragColor = vec4(c * GAIN, 1.0);
}
