// Shared by the depth-of-field passes: lens parameters, linear depth, circle of confusion.
#ifndef DOF_COMMON_GLSL
#define DOF_COMMON_GLSL

/// @group("Lens") @range(0.2, 60) @log @label("Focus distance") @tip("Distance in focus (scene units, metres)")
uniform float focusDistance = 4.0;
/// @group("Lens") @range(1, 22) @log @label("f-stop") @tip("Aperture A = focal length / f-stop")
uniform float fStop = 2.0;
/// @group("Lens") @range(10, 300) @log @label("Focal length (mm)")
uniform float focalLength = 85.0;
/// @group("Lens") @range(0.005, 1) @log @label("Largest CoC (mm)") @tip("Circle of confusion that gets the full blur: r = saturate(c / cocMax)")
uniform float cocMax = 0.12;
/// @group("Layers") @range(0.2, 60) @log @label("Split depth") @tip("Far layer from here to the camera's far plane, near layer up to here")
uniform float zSplit = 6.0;
/// @group("Debug") @range(-1, 1) @label("Force blur factor") @tip("-1: from depth; 0..1: this r everywhere (oracle tests)")
uniform float blurOverride = -1.0;
/// @group("Kernel") @label("Half-texel trick") @tip("Inner fetches half a texel off: each averages 2x2 texels [talk]")
uniform bool bilinearTrick = true;

uniform mat4 u_projection;  // the camera's: tells a perspective camera from an orthographic one

// Depth is stored hyperbolically [talk]: back to view distance for a layer drawn with planes n, f.
// An orthographic camera stores it linearly.
float dofLinearDepth(float d, float n, float f) {
    if (u_projection[3][3] == 1.0) return n + d * (f - n);
    return n * f / (f - d * (f - n));
}

// Thin lens: c = A f |z - zf| / (z (zf - f)), A = f / N; units metres, cocMax in millimetres.
float dofBlurFactor(float z) {
    if (blurOverride >= 0.0) return clamp(blurOverride, 0.0, 1.0);
    float f = focalLength * 0.001;
    float aperture = f / fStop;
    float c = aperture * f * abs(z - focusDistance) / (max(z, 1e-6) * max(focusDistance - f, 1e-6));
    return clamp(c / (cocMax * 0.001), 0.0, 1.0);
}

// Inner fetches: the centre and four diagonals half a texel out (scaled by r): with linear
// filtering each diagonal averages a 2x2 block, so five fetches cover 3x3 texels [talk].
const vec2 DOF_INNER[5] = vec2[5](vec2(0.0), vec2(0.5, 0.5), vec2(-0.5, 0.5), vec2(0.5, -0.5), vec2(-0.5, -0.5));

vec2 dofInner(int i, float r) {
    return DOF_INNER[i] * r * (bilinearTrick ? 1.0 : 2.0);
}

#endif
