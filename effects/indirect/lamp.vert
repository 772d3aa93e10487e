// Lamp markers: one instance of the unit sphere per light, moved to its position (the positions
// are parameters, so the meshes' fixed transforms cannot follow them). gl_InstanceID picks the light.
#include "lights.glsl"

in vec3 a_position;
out vec3 v_color;

uniform mat4 u_viewProjection;
uniform float lampRadius = 0.04;  // @range(0, 0.2) @group("Lights") @tip("Size of the light markers (0 hides them)")

void main() {
    vec3 pos[3] = vec3[3](light0Pos, light1Pos, carriedPos);
    vec3 col[3] = vec3[3](light0(), light1(), carried());
    v_color = col[gl_InstanceID];
    gl_Position = u_viewProjection * vec4(pos[gl_InstanceID] + a_position * lampRadius, 1.0);
}
