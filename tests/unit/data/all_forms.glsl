#version 330 core
// Every uniform declaration and annotation form fxlab reads (see docs/annotations.md).
// Expected results: tests/unit/test_params_build.py; also used by the `fxlab params --json` test.
#define TAPS 3
#define PI 3.14159
const float TAU = PI * 2.0;

/* uniform float notAUniform = 1.0;   (inside a block comment: not a declaration) */
// uniform float alsoNot;             (inside a line comment: not a declaration)

// Built-ins: returned by the parser, never parameters.
uniform float u_time;
uniform vec2 u_resolution;

// Scalars and literal forms.
uniform float specExp = 4000.0;  // @range(1, 8000) @log @group("Cornea") @label("Specular exponent")
uniform float wrap = 0.2;        // @range(0, 1) @step(0.01) @tip("Wrap lighting, 0 to 1")
uniform float gain = 1.;         // Overall gain of the effect
uniform float bias = .5;
uniform float tiny = 1e-3;
uniform float suffixed = 2.0f;
uniform float negative = -0.25;
uniform float zero;
uniform float twoPi = 3.14159 * 2.0;
uniform float tau = TAU;
uniform int marchMode = 1;       // @enum(Parallax, Distance)
uniform int quality = 2;         // @enum("Low", "Medium", "High")
uniform int steps = 0x1F;
uniform uint seed = 3u;
uniform int offsetPx = -4;
uniform bool showVeins = true;   // @group(Skin)
uniform bool debugView = false;  // @hidden
uniform float drift = 0.5;       // @soft

/// Noise frequency of layer one.
/// @range(8, 64) @step(1)
/// @group("Noise")
uniform float noiseFreq = 16.0;

// Several names in one declaration: the annotations apply to all of them.
uniform float a = 1.0, b, c = 2.0;  // @range(0, 5)

// Layout and precision qualifiers.
layout(location = 3) uniform float located = 0.75;
uniform highp float highValue = 1.5;
uniform mediump vec3 tint = vec3(0.5);  // @color
layout(binding = 2) uniform sampler2D veinMap;  // @texture("textures/veins.png")
uniform samplerCube envMap;
uniform sampler2DShadow shadowMap;  // @hidden

// Vectors.
uniform vec3 irisColor = vec3(0.25, 0.45, 0.8);  // @color @group("Eye")
uniform vec4 glow = vec4(vec3(2.0), 0.5);        // @color
uniform vec4 rimColor;                           // @color
uniform vec2 offset = vec2(0.1, -0.3);
uniform ivec2 cells = ivec2(4, 8);
uniform uvec3 counts = uvec3(1u, 2u, 3u);
uniform bvec2 flags = bvec2(true, false);

// Matrices (values are column-major).
uniform mat3 basis = mat3(1.0);
uniform mat2 scale2 = mat2(2.0);
uniform mat4 xform;
uniform mat2x3 shear = mat2x3(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);

// Arrays.
uniform float weights[5] = float[](0.1, 0.2, 0.4, 0.2, 0.1);
uniform float taps[TAPS] = float[3](1.0, 2.0, 3.0);
uniform vec3 palette[2] = vec3[2](vec3(1.0, 0.0, 0.0), vec3(0.0, 0.0, 1.0));  // @color
uniform float kernel[4];
uniform float[2] pair = float[2](1.0, 2.0);

// A declaration over several lines; its inner comments count too.
uniform vec4 multi =
    vec4(0.1,
         0.2,   // @range(0, 1)
         0.3, 0.4);

// Both #if branches are read; the identical twin is dropped.
#ifdef HIGH_QUALITY
uniform float detail = 1.0;
uniform float hqOnly = 3.0;  // @range(0, 10)
#else
uniform float detail = 1.0;
#endif

// Problems: each is a warning, never an error.
struct Light { vec3 position; };
uniform Light light;
uniform Lights { vec4 positions[4]; } lights;
uniform float swizzled = vec2(1.0, 2.0).y;  // @range(1)
uniform float typo = 1.0;  // @rnage(0, 2)

out vec4 fragColor;

void main() {
    fragColor = vec4(specExp + wrap);
}
