// The face around the eye: one height field z(x, y) facing the camera (+Z), a lid shell of radius
// LID_RADIUS over the eyeball blended by a smooth max into a brow and cheek, and the almond-shaped
// opening through which the eyeball shows. The shadow pass cuts the same opening.
#ifndef IRIS_FACE_GLSL
#define IRIS_FACE_GLSL
#include "gaze.glsl"

uniform bool showFace = true;  // @group("Face") @tip("Eyelids and skin around the eye (off: the bare eyeball)")
uniform float lidWidth = 0.92;  // @range(0.6, 1.0) @group("Face") @tip("Half-width of the eye opening")
uniform float upperLid = 0.5;   // @range(0.1, 0.9) @group("Face") @tip("Height of the upper lid's edge above the centre")
uniform float lowerLid = 0.4;   // @range(0.1, 0.9) @group("Face") @tip("Depth of the lower lid's edge below the centre")
/// @range(0, 1) @group("Face") @label("Lids follow the gaze")
/// @tip("The upper lid lowers with a downward look (one to one with the iris at 1) and rises half as much with an upward one; the lower lid follows a little")
uniform float lidFollow = 0.8;

const float LID_RADIUS = 1.07;

// Height and its gradient (z, dz/dx, dz/dy), analytic: the skin takes its normal per fragment,
// because the blend from lid to face is steeper than the grid.
vec3 faceHeightGrad(vec2 xy) {
    float s2 = LID_RADIUS * LID_RADIUS - dot(xy, xy);
    float shell = sqrt(max(s2, 0.0));
    vec2 dShell = s2 > 1e-6 ? -xy / shell : vec2(0.0);
    float dy = xy.y - 1.25;
    float brow = 0.16 * exp(-dy * dy / 0.12) * exp(-xy.x * xy.x / 2.5);
    float x2 = xy.x * xy.x;
    float base = 0.5 + brow - 0.04 * x2 / (1.0 + x2);
    vec2 dBase = vec2(brow * (-2.0 * xy.x / 2.5) - 0.08 * xy.x / ((1.0 + x2) * (1.0 + x2)), brow * (-2.0 * dy / 0.12));
    float k = 0.25;  // smooth maximum: the lids meet the face in a rounded socket, not a crease
    float hr = 0.5 + 0.5 * (shell - base) / k;
    float h = clamp(hr, 0.0, 1.0);
    vec2 dh = (hr > 0.0 && hr < 1.0) ? 0.5 / k * (dShell - dBase) : vec2(0.0);
    float z = mix(base, shell, h) + k * h * (1.0 - h) * 0.5;
    vec2 dz = mix(dBase, dShell, h) + (shell - base) * dh + 0.5 * k * (1.0 - 2.0 * h) * dh;
    return vec3(z, dz);
}

float faceHeight(vec2 xy) {
    return faceHeightGrad(xy).x;
}

vec3 faceNormal(vec2 xy) {
    vec3 g = faceHeightGrad(xy);
    return normalize(vec3(-g.y, -g.z, 1.0));
}

// The lid edges' heights at the centre (upper above, lower below) for the gaze: the iris' top
// moves by sin(pitch), the upper lid with it looking down and half as much looking up, the
// lower lid by a third and a sixth of that.
vec2 lidHeights() {
    float s = sin(radians(gaze.y));
    float up = upperLid + lidFollow * s * (s < 0.0 ? 1.0 : 0.5);
    float low = lowerLid - lidFollow * s * (s < 0.0 ? 0.35 : 0.15);
    // snapped to 1/4096: a compiler folding the uniforms (baked exports) and the GPU running them
    // differ in the last bits, which would flip the pixels that lie exactly on the lids' edge
    return clamp(floor(vec2(up, low) * 4096.0 + 0.5) / 4096.0, 0.05, 0.95);
}

// The lid margins: height of the upper and the lower edge at x (almond shape, corners at lidWidth).
vec2 lidEdges(float x, vec2 lids) {
    float u = x * (1.0 / lidWidth);  // (a reciprocal, not x / lidWidth: folded or not, the same bits)
    float s = clamp(1.0 - u * u, 0.0, 1.0);
    return vec2((lids.x + 0.05 * x) * pow(s, 0.85), -lids.y * pow(s, 1.2));
}

// Signed distance-like measure to the lid edges: positive inside the opening.
float openingInside(vec2 xy) {
    vec2 e = lidEdges(xy.x, lidHeights());
    return min(min(e.x - xy.y, xy.y - e.y), lidWidth - abs(xy.x));
}
#endif
