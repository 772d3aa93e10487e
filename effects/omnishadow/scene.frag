// The indirect room lit by one point light whose shadow comes from the chosen method:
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

/// @enum(Virtual cube, Real depth cube, Soft (cube alpha), Combined, None) @group("Shadow") @label("Method")
/// @tip("Combined: the virtual cube's hard shadow of everything times the character's soft shadow; None: no lookup at all")
uniform int method = 0;
uniform float shadowAmount = 1.0;  // @range(0, 1) @group("Shadow") @label("Strength")
uniform vec3 lightColor = vec3(1.0, 0.88, 0.72);  // @color @group("Light") @label("Colour")
uniform float lightIntensity = 3.0;  // @range(0, 10) @group("Light") @label("Intensity")
/// @group("Light") @range(0.5, 10) @label("Falloff distance") @tip("Power halves at this distance: 1 / (1 + (d / r)^2)")
uniform float lightRange = 3.0;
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
    if (method == 1) return realShadow(L);
    float soft = texture(u_soft, L).a;
    if (method == 2) return soft;
    float hard = virtualShadow(L);
    return method == 3 ? hard * soft : hard;
}

void main() {
    vec3 N = normalize(v_normal);
    vec3 albedo = u_meshIndex < 4 ? surfaceAlbedo(u_meshIndex, N, v_uv, 0.0) : characterColor;
    vec3 L = v_worldPos - lightPos;
    float d = length(L);
    float falloff = 1.0 / (1.0 + (d * d) / (lightRange * lightRange));
    float nl = max(dot(N, -L / max(d, 1e-5)), 0.0);
    float shadow = mix(1.0, shadowTerm(L), shadowAmount);
    vec3 light = ambient + lightColor * lightIntensity * nl * falloff * shadow;
    if (view == 1) {
        fragColor = vec4(vec3(shadow), 1.0);
    } else if (view == 2) {
        fragColor = vec4(fract(virtualUV(L) * ATLAS_SIZE), 0.0, 1.0);
    } else if (view == 3) {
        fragColor = vec4(vec3(float(cubeFace(L)) / 5.0), 1.0);
    } else if (view == 4) {
        float v = virtualShadow(L), r = realShadow(L);
        fragColor = vec4(max(r - v, 0.0), max(v - r, 0.0), 0.0, 1.0) + vec4(vec3(0.25 * min(v, r)), 0.0);
    } else {
        fragColor = toDisplay(albedo * light);
    }
}
