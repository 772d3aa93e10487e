// The eyeball mesh: a 50x50 UV sphere [talk] slightly larger than the unit sphere the fragment
// shader traces, so every pixel of the traced ball is covered (its facets lie inside radius 1/cos).
in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_viewProjection;

out vec3 v_worldPos;

void main() {
    vec4 world = u_model * vec4(a_position, 1.0);
    v_worldPos = world.xyz;
    gl_Position = u_viewProjection * world;
}
