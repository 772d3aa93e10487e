// One draw for six faces: every triangle is emitted once per face with gl_Layer = face.
layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;
in vec3 v_worldPos[];
out vec3 g_worldPos;
uniform mat4 u_faceViews[6];
uniform mat4 u_faceProjection;
void main() {
    for (int face = 0; face < 6; ++face) {
        for (int i = 0; i < 3; ++i) {
            gl_Layer = face;
            g_worldPos = v_worldPos[i];
            gl_Position = u_faceProjection * u_faceViews[face] * vec4(v_worldPos[i], 1.0);
            EmitVertex();
        }
        EndPrimitive();
    }
}
