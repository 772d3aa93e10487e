// One small glowing sphere at each light: the sphere mesh is emitted three times, moved to the
// light positions (which are parameters, so the meshes' fixed transforms cannot follow them).
#include "lights.glsl"

layout(triangles) in;
layout(triangle_strip, max_vertices = 9) out;

in vec3 v_local[];
out vec3 g_color;

uniform mat4 u_viewProjection;
uniform float lampRadius = 0.04;  // @range(0, 0.2) @group("Lights") @tip("Size of the light markers (0 hides them)")

void main() {
    vec3 pos[3] = vec3[3](light0Pos, light1Pos, carriedPos);
    vec3 col[3] = vec3[3](light0(), light1(), carried());
    for (int i = 0; i < 3; ++i) {
        for (int v = 0; v < 3; ++v) {
            g_color = col[i];
            gl_Position = u_viewProjection * vec4(pos[i] + v_local[v] * lampRadius, 1.0);
            EmitVertex();
        }
        EndPrimitive();
    }
}
