// Occluders seen from the spot light. The face grid is bent as in face.vert; with OCCLUDER_MESH
// (oracle tests) a mesh is drawn as it is, placed by its model matrix.
#include "glsl/spot.glsl"
#include "glsl/face.glsl"

in vec3 a_position;
uniform mat4 u_model;

out vec3 v_worldPos;

void main() {
#ifdef OCCLUDER_MESH
    v_worldPos = (u_model * vec4(a_position, 1.0)).xyz;
#else
    vec2 xy = vec2(a_position.x, -a_position.z);
    v_worldPos = vec3(xy, faceHeight(xy));
#endif
    gl_Position = spotViewProjection() * vec4(v_worldPos, 1.0);
}
