// The eyeball mesh: a 50x50 UV sphere [talk] slightly larger than the unit sphere the fragment
// shader traces, so every pixel of the traced ball is covered (its facets lie inside radius 1/cos).
// The mesh turns with the gaze (its pole is the gaze axis). The gaze basis and the spot's matrix
// and cone depend on uniforms only: built here, once per vertex, and handed on flat, where a
// software rasterizer would build them per pixel.
//
// EYE_PART 1 (sclera) presses the cap above the split (plus a margin) onto the circle at its
// latitude, EYE_PART 2 (iris) the rest below it: each pass rasterizes only its part of the ball
// (the fragment shader discards the margin by the traced point), so no pixel runs both the iris'
// refraction and the sclera's veins. Vertices keep their longitude (from u), so the pressed
// triangles degenerate. EYE_PART 0 draws the whole ball in one pass.
#include "glsl/gaze.glsl"
#include "glsl/lights.glsl"

#ifndef EYE_PART
#define EYE_PART 0
#endif

in vec3 a_position;
in vec2 a_uv;
uniform mat4 u_model;
uniform mat4 u_viewProjection;

out vec3 v_worldPos;
flat out mat3 v_toWorld;
flat out mat4 v_spotVP;
flat out vec4 v_spotAxisOuter;
flat out float v_spotInner;

const float PART_MARGIN = 0.03;  // in dot(p, gaze): the mesh point and the traced hit differ a little

vec3 pressed(vec3 pos, float latitude) {
    float r = length(pos);
    float phi = 6.28318531 * a_uv.x;  // the lathe's longitude: x = cos, z = -sin
    float ring = sqrt(max(1.0 - latitude * latitude, 0.0));
    return r * vec3(ring * cos(phi), latitude, -ring * sin(phi));
}

void main() {
    vec3 pos = a_position;
#if EYE_PART == 1
    float cut = partSplit() + PART_MARGIN;
    if (pos.y > cut * length(pos)) pos = pressed(pos, cut);
#elif EYE_PART == 2
    float cut = partSplit() - PART_MARGIN;
    if (pos.y < cut * length(pos)) pos = pressed(pos, cut);
#endif
    v_toWorld = gazeBasis();
    vec4 world = u_model * vec4(v_toWorld * pos, 1.0);
    v_worldPos = world.xyz;
    v_spotVP = spotViewProjection();
    v_spotAxisOuter = spotAxisOuter();
    v_spotInner = spotInner();
    gl_Position = u_viewProjection * world;
}
