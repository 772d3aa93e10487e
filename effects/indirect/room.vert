// fxlab/mesh.vert plus the material colour, picked once per vertex: it depends only on the mesh
// and, for the room box, on which wall (its flat normal), and llvmpipe would otherwise run every
// branch of meshColor for every pixel. The radiance and room passes draw [shelf, table, toolbox,
// room]: the furniture first, so the walls behind it fail the depth test before they are shaded;
// materials.glsl numbers the meshes [room, shelf, table, toolbox], hence the rotation below.
#define MATERIAL_COLOURS_ONLY
#include "materials.glsl"

in vec3 a_position;
in vec3 a_normal;
in vec2 a_uv;

uniform mat4 u_model;
uniform mat4 u_viewProjection;
uniform mat3 u_normalMatrix;
uniform int u_meshIndex;

out vec3 v_worldPos;
out vec3 v_normal;
out vec2 v_uv;
flat out vec3 v_color;

void main() {
    vec4 world = u_model * vec4(a_position, 1.0);
    v_worldPos = world.xyz;
    v_normal = normalize(u_normalMatrix * a_normal);
    v_uv = a_uv;
    v_color = meshColor(u_meshIndex == 3 ? 0 : u_meshIndex + 1, v_normal);
    gl_Position = u_viewProjection * world;
}
