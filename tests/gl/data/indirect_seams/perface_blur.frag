// Test-only: the "plain per-face blur" the talk warns about: a Gaussian along s or t inside
// each face, clamped at the face border, so neighbouring faces never see each other.
#include "cube.glsl"

out vec4 fragColor;
uniform samplerCube u_source;
uniform int u_face;
uniform vec2 u_texelSize;
uniform float perFaceSigma = 4.0;  // texels

#ifndef AXIS
#define AXIS 0
#endif

void main() {
    vec2 st = gl_FragCoord.xy * u_texelSize;
    vec2 dir = (AXIS == 0 ? vec2(1.0, 0.0) : vec2(0.0, 1.0)) * u_texelSize;
    vec4 sum = vec4(0.0);
    float total = 0.0;
    for (int k = -12; k <= 12; ++k) {
        vec2 p = clamp(st + float(k) * dir, 0.5 * u_texelSize, 1.0 - 0.5 * u_texelSize);
        float w = exp(-0.5 * float(k * k) / (perFaceSigma * perFaceSigma));
        sum += w * texture(u_source, cubeFaceDirection(u_face, p));
        total += w;
    }
    fragColor = sum / total;
}
