// fxlab built-in mesh vertex shader: world-space position, normal, tangent frame and uv.
// Use it with `vertex: fxlab/mesh.vert` or write your own with the same attribute names.
in vec3 a_position;
in vec3 a_normal;
in vec2 a_uv;
in vec4 a_tangent;

uniform mat4 u_model;
uniform mat4 u_viewProjection;
uniform mat3 u_normalMatrix;

out vec3 v_worldPos;
out vec3 v_normal;
out vec4 v_tangent;
out vec2 v_uv;

void main() {
    vec4 world = u_model * vec4(a_position, 1.0);
    v_worldPos = world.xyz;
    v_normal = normalize(u_normalMatrix * a_normal);
    v_tangent = vec4(normalize(mat3(u_model) * a_tangent.xyz), a_tangent.w);
    v_uv = a_uv;
    gl_Position = u_viewProjection * world;
}
