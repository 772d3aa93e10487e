layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;
void main() {
    for (int f = 0; f < 6; ++f) {
        for (int i = 0; i < 3; ++i) { gl_Layer = f; gl_Position = gl_in[i].gl_Position; EmitVertex(); }
        EndPrimitive();
    }
}
