// Texture-space spot shadows of the cornea: the 4x4 PCF [talk] at the cornea point p of the eye's
// iris part, computed once a frame on a grid instead of once per pixel. p lies on the unit ball, a
// surface fixed in eye space, so its shadow is a function of its (x, z) alone, whatever the view;
// the grid is the square |x|, |z| <= the part split's radius (glsl/shadowbake.glsl), which holds
// every p of the iris part. r: the 4x4 PCF at p; g: the 2x2 (one bilinear fetch) at p, the
// highlight's. (The iris point q's PCF is baked with the iris, iris_pattern.frag.)
#include "glsl/gaze.glsl"
#include "glsl/shadow.glsl"
#include "glsl/shadowbake.glsl"

out vec4 fragColor;

void main() {
    vec2 xz = shadowBakePoint(gl_FragCoord.xy);
    mat4 spotVP = spotViewProjection();
    vec3 pw = gazeBasis() * vec3(xz.x, sqrt(max(1.0 - dot(xz, xz), 0.0)), xz.y);
    fragColor = vec4(spotShadow(spotVP, pw), spotShadowBilinear(spotVP, pw), 0.0, 1.0);
}
