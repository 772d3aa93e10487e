// Lamp markers: a unit sphere handed to the geometry shader in object space.
in vec3 a_position;
out vec3 v_local;

void main() {
    v_local = a_position;
    gl_Position = vec4(a_position, 1.0);
}
