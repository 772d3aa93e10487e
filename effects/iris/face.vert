// The face grid (a plane in XZ) bent into the height field of glsl/face.glsl, seen by the camera.
#include "glsl/face.glsl"
#include "glsl/lights.glsl"

in vec3 a_position;
uniform mat4 u_viewProjection;

out vec3 v_worldPos;
flat out mat4 v_spotVP;  // uniform terms for the skin's lookups, once per vertex
flat out vec4 v_spotAxisOuter;
flat out float v_spotInner;

void main() {
    vec2 xy = vec2(a_position.x, -a_position.z);
    v_worldPos = vec3(xy, faceHeight(xy));
    v_spotVP = spotViewProjection();
    v_spotAxisOuter = spotAxisOuter();
    v_spotInner = spotInner();
    gl_Position = u_viewProjection * vec4(v_worldPos, 1.0);
}
