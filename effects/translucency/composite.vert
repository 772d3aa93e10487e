// The fullscreen triangle of fxlab/fullscreen.vert, plus the view ray's near and far points at
// its corners: interpolated linearly, they give every pixel its ray without a per-pixel inverse.
#include "common/scene.glsl"

out vec2 v_uv;
noperspective out vec4 v_rayNear;
noperspective out vec4 v_rayFar;

void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    v_uv = p;
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
    sceneRayPoints(p * 2.0 - 1.0, v_rayNear, v_rayFar);
}
