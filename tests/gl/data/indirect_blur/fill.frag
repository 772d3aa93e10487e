// Test-only: f(d) = bias + G d on every texel of the cube, d rebuilt by effects/indirect's
// cubeFaceDirection (so the test also checks that reconstruction against numpy).
#include "cube.glsl"

out vec4 fragColor;
uniform int u_face;
uniform vec2 u_texelSize;
uniform vec4 fillBias = vec4(0.25, 0.5, 0.75, 1.0);
uniform vec4 fillGainX = vec4(0.0);  // column of G multiplying d.x
uniform vec4 fillGainY = vec4(0.0);
uniform vec4 fillGainZ = vec4(0.0);

void main() {
    vec3 d = normalize(cubeFaceDirection(u_face, gl_FragCoord.xy * u_texelSize));
    fragColor = fillBias + fillGainX * d.x + fillGainY * d.y + fillGainZ * d.z;
}
