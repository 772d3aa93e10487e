// Texture-space spot shadows: the 4x4 PCF [talk] of the points the eye's iris part looks up,
// computed once a frame on a grid instead of once per pixel. Both points lie on surfaces fixed in
// eye space, the traced iris hit q on the iris sphere and the cornea point p on the unit ball, so
// each is a function of its (x, z) alone, whatever the view; the grid is the square |x|, |z| <= the
// part split's radius (glsl/shadowbake.glsl), which holds every p of the iris part and every q
// under the cap. r: the 4x4 PCF at q; g: at p; b: the 2x2 (one bilinear fetch) at p, the highlight's.
#include "glsl/gaze.glsl"
#include "glsl/shadow.glsl"
#include "glsl/shadowbake.glsl"

out vec4 fragColor;

void main() {
    vec2 xz = shadowBakePoint(gl_FragCoord.xy);
    mat3 toWorld = gazeBasis();
    mat4 spotVP = spotViewProjection();
    vec3 qw = toWorld * irisSpherePoint(xz);
    vec3 pw = toWorld * vec3(xz.x, sqrt(max(1.0 - dot(xz, xz), 0.0)), xz.y);
    fragColor = vec4(spotShadow(spotVP, qw), spotShadow(spotVP, pw), spotShadowBilinear(spotVP, pw), 1.0);
}
