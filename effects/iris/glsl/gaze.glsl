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

// The iris sphere (a cap through the limbus ring whose apex sits irisDome above it): its centre
// height and radius, and its point above (x, z).
uniform float irisDome = 0.06;     // @range(0, 0.1) @group("Iris") @tip("How far the iris bulges towards the cornea")

vec2 irisSphere() {
    float rim2 = max(1.0 - irisThreshold * irisThreshold, 1e-6);
    float dome = max(irisDome, 0.005);  // keeps r2^2 within float precision
    float r2 = (rim2 + dome * dome) / (2.0 * dome);
    return vec2(irisThreshold + dome - r2, r2);
}

vec3 irisSpherePoint(vec2 xz) {
    vec2 s = irisSphere();
    return vec3(xz.x, s.x + sqrt(max(s.y * s.y - dot(xz, xz), 0.0)), xz.y);
}

// Columns map eye space (gaze = +Y) to world space; default gaze looks at +Z (the camera).
// The sines and cosines are snapped to 2^-20 and the rest is plain arithmetic (the basis is
// orthonormal by construction, no normalize): a compiler folding the uniforms (baked exports) and
// the GPU running them then build the same bits, where sin() and inversesqrt() may differ in the
// last ones and move the eyeball caster's cornea edge by a shadow-map texel.
mat3 gazeBasis() {
    vec4 sc = vec4(sin(radians(gaze)), cos(radians(gaze)));
    sc = floor(sc * 1048576.0 + 0.5) / 1048576.0;  // (sin yaw, sin pitch, cos yaw, cos pitch)
    vec3 fwd = vec3(sc.x * sc.w, sc.y, sc.z * sc.w);
    vec3 right = vec3(sc.z, 0.0, -sc.x);  // normalize(cross(+Y, fwd))
    vec3 up = cross(fwd, right);
    return mat3(right, fwd, -up);
}
#endif
