// Bakes the iris into the `irisPattern` texture over the iris plane, once a frame: texel (i, j) is
// the iris-plane point ((i, j) + 0.5) / size * 2 - 1, in units where the limbus ring has radius 1,
// so the eye looks it up at its traced q with one fetch and no angle to work out per pixel.
// rgb: the iris (the procedural pattern or the photograph) at the point's angle (periodic, so no
// seam where atan wraps) and its band between pupil and limbus, so dilation stretches it; the
// pupil's sharp edge is the eye's. a: the spot's 4x4 PCF [talk] at the point of the iris sphere
// above it, the traced q: q lies on a surface fixed in eye space, so its shadow depends on (x, z)
// alone, whatever the view (texture-space shadows; the cornea's are shadow_bake.frag's).
#include "glsl/gaze.glsl"
#include "glsl/iris.glsl"
#include "glsl/shadow.glsl"

out vec4 fragColor;

void main() {
    vec2 q = gl_FragCoord.xy / IRIS_PATTERN_SIZE * 2.0 - 1.0;
    float a = atan(q.y, q.x) / 6.28318531;  // turns, -0.5..0.5
    float band = clamp((length(q) - pupilRadius) / max(1.0 - pupilRadius, 1e-3), 0.0, 1.0);
    vec3 iris = useIrisMap ? irisPhoto(a, band) : irisPattern(a, band);
    float rim = sqrt(max(1.0 - irisThreshold * irisThreshold, 1e-6));
    vec3 qw = gazeBasis() * irisSpherePoint(q * rim);
    fragColor = vec4(iris, spotShadow(spotViewProjection(), qw));
}
