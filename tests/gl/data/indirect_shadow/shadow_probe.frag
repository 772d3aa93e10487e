// Test-only: effects/indirect's softShadow for a receiver behind the ball (pixel 0) and one on
// the far side of the light (pixel 1).
#include "lights.glsl"
#include "indirect.glsl"

out vec4 fragColor;
uniform samplerCube u_irradiance;
uniform vec3 ballCentre = vec3(1.2, 0.4, -0.7);  // matches the mesh's translate

void main() {
    vec3 toBall = ballCentre - carriedPos;
    vec3 P = int(gl_FragCoord.x) == 0 ? carriedPos + 2.5 * toBall : carriedPos - 2.5 * toBall;
    fragColor = vec4(softShadow(u_irradiance, P, carriedPos));
}
