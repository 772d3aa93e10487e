// The face around the eye: one height field z(x, y) facing the camera (+Z), a lid shell of radius
// LID_RADIUS over the eyeball blended by a smooth max into a brow and cheek, and the almond-shaped
// opening through which the eyeball shows. The shadow pass cuts the same opening.
#ifndef IRIS_FACE_GLSL
#define IRIS_FACE_GLSL

uniform bool showFace = true;  // @group("Face") @tip("Eyelids and skin around the eye (off: the bare eyeball)")
uniform float lidWidth = 0.92;  // @range(0.6, 1.0) @group("Face") @tip("Half-width of the eye opening")
uniform float upperLid = 0.5;   // @range(0.1, 0.9) @group("Face") @tip("Height of the upper lid's edge above the centre")
uniform float lowerLid = 0.4;   // @range(0.1, 0.9) @group("Face") @tip("Depth of the lower lid's edge below the centre")

const float LID_RADIUS = 1.07;

float faceHeight(vec2 xy) {
    float shell = sqrt(max(LID_RADIUS * LID_RADIUS - dot(xy, xy), 0.0));
    float brow = 0.16 * exp(-(xy.y - 1.25) * (xy.y - 1.25) / 0.12) * exp(-xy.x * xy.x / 2.5);
    float base = 0.5 + brow - 0.04 * xy.x * xy.x / (1.0 + xy.x * xy.x);
    float k = 0.25;  // smooth maximum: the lids meet the face in a rounded socket, not a crease
    float h = clamp(0.5 + 0.5 * (shell - base) / k, 0.0, 1.0);
    return mix(base, shell, h) + k * h * (1.0 - h) * 0.5;
}

vec3 faceNormal(vec2 xy) {
    const float e = 0.004;
    float dx = faceHeight(xy + vec2(e, 0.0)) - faceHeight(xy - vec2(e, 0.0));
    float dy = faceHeight(xy + vec2(0.0, e)) - faceHeight(xy - vec2(0.0, e));
    return normalize(vec3(-dx, -dy, 2.0 * e));
}

// Signed distance-like measure to the lid edges: positive inside the opening.
float openingInside(vec2 xy) {
    float s = clamp(1.0 - (xy.x / lidWidth) * (xy.x / lidWidth), 0.0, 1.0);
    float top = (upperLid + 0.05 * xy.x) * pow(s, 0.85);
    float bottom = -lowerLid * pow(s, 1.2);
    return min(min(top - xy.y, xy.y - bottom), lidWidth - abs(xy.x));
}
#endif
