// Every mesh pass of the effect: world position, normal and uv, projected by the scene camera
// (the orbit camera, or the oracle's orthographic one).
#include "common/scene.glsl"

in vec3 a_position;
in vec3 a_normal;
in vec2 a_uv;

uniform mat4 u_model;
uniform mat3 u_normalMatrix;

out vec3 v_worldPos;
out vec3 v_normal;
out vec2 v_uv;

void main() {
    vec4 world = u_model * vec4(a_position, 1.0);
    v_worldPos = world.xyz;
    v_normal = normalize(u_normalMatrix * a_normal);
    v_uv = a_uv;
    gl_Position = sceneViewProjection() * world;
}
