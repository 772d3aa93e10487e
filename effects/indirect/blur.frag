// One cylindrical blur of the cube around axis AXIS (0 = X, 1 = Y, 2 = Z), drawn once per face:
// each texel's direction is rebuilt from its face and (s, t), so taps cross face borders freely.
// With MERGE_TAPS defined, neighbouring taps merge in pairs into one filtered fetch each: right
// on a cube whose texels are about as wide as the tap spacing (effects/indirect blurs a 24x24
// reduction); without it, one fetch per tap (for fine cubes, and as the reference).
#include "cube.glsl"

out vec4 fragColor;

uniform samplerCube u_source;  // @hidden bound by the graph
uniform int u_face;
uniform vec2 u_texelSize;

uniform float blurHalfAngle = 30.0;  // @range(5, 60) @group("Blur") @label("Half-angle (degrees)")
uniform int blurTaps = 21;           // @range(5, 31) @step(2) @group("Blur") @label("Taps")
uniform float blurSigma = 0.5;       // @range(0.2, 2) @group("Blur") @tip("Gaussian sigma as a fraction of the half-angle")

#ifndef AXIS
#define AXIS 0
#endif

void main() {
    vec3 d = normalize(cubeFaceDirection(u_face, gl_FragCoord.xy * u_texelSize));
    vec3 axis = AXIS == 0 ? vec3(1.0, 0.0, 0.0) : (AXIS == 1 ? vec3(0.0, 1.0, 0.0) : vec3(0.0, 0.0, 1.0));
#ifdef MERGE_TAPS
    fragColor = cylinderBlurMerged(u_source, d, axis, radians(blurHalfAngle), blurTaps, blurSigma);
#else
    fragColor = cylinderBlur(u_source, d, axis, radians(blurHalfAngle), blurTaps, blurSigma);
#endif
}
