// The indirect room lit by two point lights whose shadows come from the chosen method:
// the virtual cube (atlas + indirection) [talk], a real depth cube, the soft cube-alpha
// shadow of the character [talk], or hard and soft together.
#include "materials.glsl"
#include "display.glsl"
#include "lookup.glsl"
#include "light.glsl"

in vec3 v_worldPos;
in vec3 v_normal;
in vec2 v_uv;
out vec4 fragColor;

uniform int u_meshIndex;            // room, shelf, table, toolbox, character
uniform samplerCube u_soft;         // @hidden bound by the graph: the blurred character mask (alpha)
uniform sampler2D u_fillAtlas;      // @hidden bound by the graph: the fill light's atlas
uniform samplerCubeShadow u_fillCube;  // @hidden bound by the graph: the fill light's depth cube

/// @enum(Virtual cube, Real depth cube, Soft (cube alpha), Combined, None) @group("Shadow") @label("Method")
/// @tip("Combined: the virtual cube's hard shadow of everything times the character's soft shadow; None: no lookup at all")
uniform int method = 0;
uniform float shadowAmount = 1.0;  // @range(0, 1) @group("Shadow") @label("Strength")
uniform vec3 lightColor = vec3(1.0, 0.88, 0.72);  // @color @group("Light") @label("Colour")
uniform float lightIntensity = 3.0;  // @range(0, 10) @group("Light") @label("Intensity")
/// @group("Light") @range(0.5, 10) @label("Falloff distance") @tip("Power halves at this distance: 1 / (1 + (d / r)^2)")
uniform float lightRange = 3.0;
uniform vec3 fillColor = vec3(0.62, 0.74, 1.0);  // @color @group("Fill light") @label("Colour")
uniform float fillIntensity = 1.0;  // @range(0, 10) @group("Fill light") @label("Intensity") @tip("0 turns it off")
uniform vec3 ambient = vec3(0.06, 0.06, 0.07);  // @color @group("Room") @tip("Stand-in for bounce light")
uniform vec3 characterColor = vec3(0.62, 0.60, 0.58);  // @color @group("Furniture") @label("Character colour")
/// @enum(Lit, Shadow term, Atlas texel, Face, Virtual vs real) @group("Debug") @label("View")
/// @tip("Atlas texel: where in its atlas texel the lookup lands (RG16F jitter shows as noise); virtual vs real: red where only the real cube lights, green where only the virtual one does")
uniform int view = 0;
/// @group("Atlas") @label("Seamless cube filtering")
/// @tip("The pitfall [measured]: on, LINEAR indirection lookups mix atlas coordinates of two faces at face borders")
uniform bool seamlessLookup = false;

float shadowTerm(vec3 L) {
    if (method == 4) return 1.0;
    if (method == 1) return realShadow(u_cube, L);
    float soft = texture(u_soft, L).a;
    if (method == 2) return soft;
    float hard = virtualShadow(u_atlas, L);
    return method == 3 ? hard * soft : hard;
}

// The fill light has hard shadows only: the talk's soft shadow is the main light's.
float fillShadowTerm(vec3 L) {
    if (method == 1) return realShadow(u_fillCube, L);
    if (method == 0 || method == 3) return virtualShadow(u_fillAtlas, L);
    return 1.0;
}

vec3 pointLight(vec3 pos, vec3 color, vec3 P, vec3 N, float shadow) {
    vec3 L = P - pos;
    float d = length(L);
    float falloff = 1.0 / (1.0 + (d * d) / (lightRange * lightRange));
    return color * max(dot(N, -L / max(d, 1e-5)), 0.0) * falloff * shadow;
}

void main() {
    vec3 N = normalize(v_normal);
    vec3 albedo = u_meshIndex < 4 ? surfaceAlbedo(u_meshIndex, N, v_uv, 0.0) : characterColor;
    vec3 L = v_worldPos - lightPos;
    float shadow = mix(1.0, shadowTerm(L), shadowAmount);
    float fillShadow = mix(1.0, fillShadowTerm(v_worldPos - fillPos), shadowAmount);
    vec3 light = ambient + pointLight(lightPos, lightColor * lightIntensity, v_worldPos, N, shadow)
               + pointLight(fillPos, fillColor * fillIntensity, v_worldPos, N, fillShadow);
    if (view == 1) {
        fragColor = vec4(vec3(shadow), 1.0);
    } else if (view == 2) {
        fragColor = vec4(fract(virtualUV(L) * ATLAS_SIZE), 0.0, 1.0);
    } else if (view == 3) {
        fragColor = vec4(vec3(float(cubeFace(L)) / 5.0), 1.0);
    } else if (view == 4) {
        float v = virtualShadow(u_atlas, L), r = realShadow(u_cube, L);
        fragColor = vec4(max(r - v, 0.0), max(v - r, 0.0), 0.0, 1.0) + vec4(vec3(0.25 * min(v, r)), 0.0);
    } else {
        fragColor = toDisplay(albedo * light);
    }
}
