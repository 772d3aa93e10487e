#version 330 core
// Fixture for tests/unit/test_shader_errors.py: the logs next to this folder were captured
// from Mesa for exactly this source tree; edit it only together with a re-capture.
#include "lib/common.glsl"
out vec4 fragColor;
in vec2 v_uv;

void main() {
    float unset;
    vec3 c = tint(v_uv) * unset;
    fragColor = vec4(c * GAIN, 1.0);
}
