// The eyeball's frame and its parts: the gaze (yaw, pitch), read by the eye (its basis) and by the
// lids (which follow it), and the limbus, where the eye's vertex shader splits the ball into a
// sclera and an iris part.
#ifndef IRIS_GAZE_GLSL
#define IRIS_GAZE_GLSL

/// @group("Gaze") @range(-60, 60) @label("Gaze yaw, pitch (degrees)")
uniform vec2 gaze = vec2(0.0, 0.0);

/// @group("Cornea") @range(0.7, 0.9) @step(0.001) @label("Iris threshold")
/// @tip("dot(normalize(p), gaze) above this is iris; 0.805 in the talk")
uniform float irisThreshold = 0.805;
uniform float limbusWidth = 0.01;  // @range(0, 0.05) @group("Cornea") @label("Limbus blend width")

// Where the two parts of the eye pass meet, in dot(p, gaze): below it the limbus blend is 0 and the
// veins have faded out, so the sclera part needs no refraction and the iris part no veins.
float partSplit() {
    return irisThreshold - max(limbusWidth, 1e-4) - 0.04;
}

// Columns map eye space (gaze = +Y) to world space; default gaze looks at +Z (the camera).
mat3 gazeBasis() {
    float yaw = radians(gaze.x), pitch = radians(gaze.y);
    vec3 fwd = normalize(vec3(sin(yaw) * cos(pitch), sin(pitch), cos(yaw) * cos(pitch)));
    vec3 right = normalize(cross(vec3(0.0, 1.0, 0.0), fwd));
    if (abs(fwd.y) > 0.999) right = vec3(1.0, 0.0, 0.0);
    vec3 up = cross(fwd, right);
    return mat3(right, fwd, -up);
}
#endif
