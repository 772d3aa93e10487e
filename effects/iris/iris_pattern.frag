// Bakes the iris (the procedural pattern or the photograph) into the polar `irisPattern` texture: x is the angle in turns
// (texel i at (i + 0.5) / width, periodic: the texture repeats), y the band from pupil (row 0) to
// limbus (last row), so the eye's lookup of band b hits b exactly at the rows' centres.
#include "glsl/iris.glsl"

out vec4 fragColor;

void main() {
    vec2 size = IRIS_PATTERN_SIZE;
    float a = gl_FragCoord.x / size.x - 0.5;  // turns, -0.5..0.5
    float band = (gl_FragCoord.y - 0.5) / (size.y - 1.0);
    fragColor = vec4(useIrisMap ? irisPhoto(a, band) : irisPattern(a, band), 1.0);
}
