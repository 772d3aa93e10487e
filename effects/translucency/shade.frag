// Shading of the visible surface: the blurred thickness picks the colour of the light that came
// through (ramp), bones and veins occlude it, the influence term says how much of it reaches
// the eye, and it is mixed with the ordinary surface colour plus the bright diffuse of the
// light on the surfaces that face it. Writes linear HDR colour; alpha = distance from the eye.
#include "common/scene.glsl"
#include "common/look.glsl"
#include "common/skin.glsl"

in vec3 v_worldPos;
in vec3 v_normal;
in vec2 v_uv;
out vec4 fragColor;

uniform sampler2D blurredThickness;
uniform sampler2D rampSkin;
uniform sampler2D rampWax;
uniform sampler2D rampJade;
uniform sampler2D veinMap;

uniform int rampSet = 0;  // @enum(Skin, Wax, Jade) @group("Translucency") @label("Ramp") @tip("Colour of the light through thin (left) to thick (right) material")
uniform float translucency = 0.95;  // @range(0, 1) @group("Translucency") @tip("k_t: how much the transmitted light replaces the surface colour")
/// @group("Translucency") @range(1, 32) @log @label("Influence exponent n")
/// @tip("pow(V.L, n): larger keeps the glow to where the light is straight behind")
uniform float influencePower = 4.0;
/// @group("Translucency") @range(0, 0.6) @label("N.L shift s")
/// @tip("(N.L + s) / (1 + s): lets light through a little past the terminator")
uniform float wrapShiftAmount = 0.3;
uniform float brightDiffuse = 1.0;  // @range(0, 2) @group("Translucency") @label("Bright diffuse") @tip("Diffuse of the light on surfaces facing it, added on top")

uniform float boneStrength = 0.5;  // @range(0, 1) @group("Bones") @label("Bone shadow") @tip("k_skel: how much the bones block the light")

uniform float veinStrength = 0.8;  // @range(0, 1) @group("Veins") @tip("k_vein: vein visibility where the skin is thin")
uniform vec3 veinColor = vec3(0.30, 0.08, 0.22);  // @color @group("Veins")
uniform vec2 veinTiling = vec2(1.0, 1.0);  // @range(0.25, 8) @group("Veins") @label("Vein tiling")

uniform vec3 surfaceColor = vec3(0.78, 0.55, 0.45);  // @color @group("Surface") @label("Surface colour (Kd)")
uniform vec3 ambientColor = vec3(0.10, 0.10, 0.13);  // @color @group("Surface") @label("Ambient")
uniform vec3 fillDirection = vec3(0.4, 0.5, 1.0);  // @range(-1, 1) @group("Surface") @label("Fill light direction") @tip("Towards the fill light, which lights the side facing the camera")
uniform vec3 fillColor = vec3(0.16, 0.17, 0.20);  // @color @group("Surface") @label("Fill light")
/// @group("Surface") @range(0, 4) @label("Front sheen")
/// @tip("Blinn-Phong highlight of the fill light on the camera side, added on top of the transmitted light: the front of the hand keeps its form where the glow fills it")
uniform float frontSheen = 1.5;
/// @group("Surface") @range(2, 128) @log @label("Front sheen exponent")
uniform float frontSheenPower = 12.0;

vec3 rampColour(float t) {
    vec2 at = vec2(t, 0.5);
    if (rampSet == 1) return texture(rampWax, at).rgb;
    if (rampSet == 2) return texture(rampJade, at).rgb;
    return texture(rampSkin, at).rgb;
}

void main() {
    vec3 N = normalize(v_normal);
    vec3 P = v_worldPos;
    vec2 tb = texture(blurredThickness, gl_FragCoord.xy / u_resolution).rg;  // a half-size map, filtered
    float t = normalisedThickness(tb.r, thicknessMin, thicknessMax);
    vec3 ramp = rampColour(t);
    float vein = texture(veinMap, v_uv * veinTiling).r;
    vec3 transl = translucentColour(ramp, t, tb.g / boneMax, boneStrength, vein, veinColor, veinStrength);

    vec3 V = toCamera(P);
    vec3 L = fromLight(P);
    float infl = influence(V, L, N, influencePower, wrapShiftAmount);
    vec3 light = lightColor * lightIntensity;
    vec3 surface = surfaceColor * (ambientColor + fillColor * max(dot(N, normalize(fillDirection)), 0.0));
    vec3 bright = brightDiffuse * surfaceColor * max(dot(N, -L), 0.0) * light;
    vec3 H = normalize(normalize(fillDirection) + V);
    vec3 sheen = frontSheen * fillColor * pow(max(dot(N, H), 0.0), frontSheenPower) * step(0.0, dot(N, V));
    vec3 colour = mix(surface, transl * light, translucency * infl) + bright + sheen;

    if (debugView == VIEW_RAMP) colour = ramp;
    else if (debugView == VIEW_INFLUENCE) colour = vec3(infl);
    else if (debugView == VIEW_VEINS) colour = vec3(vein * (1.0 - t) * veinStrength);
    else if (debugView == VIEW_SURFACE) colour = surface;
    else if (debugView == VIEW_TRANSLUCENT) colour = transl;
    fragColor = vec4(colour, rayDistance(P));  // alpha: coverage and depth for the composite
}
