// Occluders seen from the spot light. The face grid is bent as in face.vert; with OCCLUDER_MESH
// (oracle tests) a mesh is drawn as it is, placed by its model matrix; with EYEBALL the eyeball mesh
// turned with the gaze, a little inside the traced ball.
#include "glsl/spot.glsl"
#include "glsl/face.glsl"

in vec3 a_position;
uniform mat4 u_model;

out vec3 v_worldPos;
out vec3 v_eyeDir;  // EYEBALL: the direction from the ball's centre, in eye space (gaze +Y)

const float BALL_CASTER = 0.985;  // radius: inside the traced unit ball, so the ball's lit side is not self-shadowed

void main() {
    v_eyeDir = vec3(0.0);
#if defined(OCCLUDER_MESH)
    v_worldPos = (u_model * vec4(a_position, 1.0)).xyz;
#elif defined(EYEBALL)
    v_eyeDir = normalize(a_position);
    v_worldPos = gazeBasis() * (BALL_CASTER * v_eyeDir);
#else
    vec2 xy = vec2(a_position.x, -a_position.z);
    v_worldPos = vec3(xy, faceHeight(xy));
#endif
    gl_Position = spotViewProjection() * vec4(v_worldPos, 1.0);
}
