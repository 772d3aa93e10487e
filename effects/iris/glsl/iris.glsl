// The iris' colour as a function of angle and of the band between pupil and limbus: the
// procedural pattern (fibres periodic in angle, a collarette, crypts) or a photograph. The
// `iris_pattern` pass bakes it once a frame into a small texture over the iris plane that the eye
// samples with one fetch, instead of 32 hashed lattice points (or a photo lookup) per pixel.
#ifndef IRIS_PATTERN_GLSL
#define IRIS_PATTERN_GLSL

uniform vec3 irisColor = vec3(0.09, 0.14, 0.2);       // @color @group("Iris") @label("Iris colour (outer)")
uniform vec3 irisInnerColor = vec3(0.15, 0.16, 0.16);  // @color @group("Iris") @label("Iris colour (around the pupil)")
uniform bool useIrisMap = false;   // @group("Iris") @tip("Use the iris texture (a photograph) instead of the procedural pattern")
uniform sampler2D irisMap;         // @texture("textures/iris.png") @group("Iris")
uniform float irisMapPupil = 0.3;  // @range(0.05, 0.7) @group("Iris") @tip("Pupil radius in the texture, as a fraction of its iris")
uniform float fibreDetail = 48.0;  // @range(8, 128) @step(1) @group("Iris") @tip("Fibres around the iris (whole number: the pattern is periodic)")

uniform float pupilRadius = 0.32;  // @range(0.1, 0.7) @group("Iris") @label("Pupil radius (dilation)") @tip("In units of the iris radius")

const vec2 IRIS_PATTERN_SIZE = vec2(320.0, 320.0);  // the irisPattern resource (effect.yaml)

uint hashu(uint x) {
    x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
    return x;
}

float lattice(int x, int y) {
    return float(hashu(uint(x + 4096) + hashu(uint(y + 4096)))) / 4294967295.0;
}

// Value noise whose lattice wraps every `period` cells in x: continuous across the wrap, so a
// pattern indexed by angle * period / 2pi has no seam at angle 0 = 2pi.
float periodicNoise(vec2 p, int period) {
    vec2 i = floor(p), f = fract(p);
    vec2 u = f * f * (3.0 - 2.0 * f);
    float per = float(period);
    int x0 = int(i.x - per * floor(i.x / per));  // floor modulo (GLSL's % is undefined for negatives)
    int x1 = x0 + 1 == period ? 0 : x0 + 1;
    int y0 = int(i.y);
    return mix(mix(lattice(x0, y0), lattice(x1, y0), u.x), mix(lattice(x0, y0 + 1), lattice(x1, y0 + 1), u.x), u.y);
}

// The pattern at angle a (turns) and band (0 at the pupil, 1 at the limbus); the fibres stretch
// with the pupil because band is relative to it.
vec3 irisPattern(float a, float band) {
    int n = max(int(fibreDetail + 0.5), 1);
    float fibres = periodicNoise(vec2(a * float(n), band * 6.0), n) * 0.6
                 + periodicNoise(vec2(a * float(2 * n) + 17.0, band * 14.0), 2 * n) * 0.4;
    float collar = 0.28 + 0.05 * periodicNoise(vec2(a * 9.0, 3.0), 9);
    float crypts = smoothstep(0.62, 0.85, periodicNoise(vec2(a * 20.0, band * 4.0 + 5.0), 20))
                 * smoothstep(collar, collar + 0.1, band) * smoothstep(0.95, 0.6, band);
    vec3 col = mix(irisInnerColor, irisColor, smoothstep(collar - 0.05, collar + 0.08, band));
    col *= 0.55 + 0.9 * fibres;
    col *= 1.0 - 0.45 * crypts;
    float ring = (band - collar) / 0.04;
    return col + 0.12 * irisInnerColor * exp(-ring * ring);
}

// The photograph (sRGB, the iris filling the square, its pupil irisMapPupil of the radius): the
// band maps to the photo's own band, so dilation remaps it too.
vec3 irisPhoto(float a, float band) {
    float rt = irisMapPupil + band * (1.0 - irisMapPupil);
    vec2 dir = vec2(cos(6.28318531 * a), sin(6.28318531 * a));
    return pow(texture(irisMap, 0.5 + 0.5 * rt * dir).rgb, vec3(2.2));
}
#endif
