// The character: direct light from the three lights plus indirect diffuse light from the
// blurred cube, looked up with the normal bent by the position, combined as in the talk:
//   diffuse_light = env_diffuse * (0.8 + 0.2 shadow) + sum (N.L_i) C_i shadow_i
//   final = diffuse_light * diffuse_color + spec_light * spec_color
#include "lights.glsl"
#include "indirect.glsl"
#include "display.glsl"

in vec3 v_worldPos;
in vec3 v_normal;
out vec4 fragColor;

uniform vec3 u_cameraPosition;
uniform samplerCube u_irradiance;  // @hidden bound by the graph: the blurred cube

/// @group("Lookup") @range(0, 10) @label("C x character height")
/// @tip("C = this / height. 0: infinitely far environment; 2.5: a large room; 7: a small room")
uniform float lookupScale = 7.0;
uniform float characterHeight = 1.8;  // @range(0.2, 5) @group("Lookup") @tip("H in C = k / H")
uniform float directAmount = 0.75;    // @range(0, 2) @group("Character") @tip("Share of direct light (talk: about 75%)")
uniform float indirectAmount = 0.25;  // @range(0, 2) @group("Character") @tip("Share of indirect light (talk: about 25%)")
uniform float envShadowFloor = 0.8;   // @range(0, 1) @group("Character") @tip("env_diffuse *= floor + (1 - floor) shadow")
uniform vec3 diffuseColor = vec3(0.72, 0.72, 0.74);  // @color @group("Character")
uniform vec3 specColor = vec3(0.35, 0.35, 0.35);     // @color @group("Character")
uniform float specExponent = 40.0;    // @range(2, 512) @log @group("Character")
/// @enum(Lit, Direct only, Indirect only, Lookup vector, Shadow term) @group("Debug") @label("Character view")
uniform int characterView = 0;

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

// The character receives no cast shadows in this effect; its shadow term is the attached
// shadow: the share of the lights' power arriving at this point from lights it faces.
float attachedShadow(vec3 P, vec3 N) {
    vec3 pos[3] = vec3[3](light0Pos, light1Pos, carriedPos);
    vec3 col[3] = vec3[3](light0(), light1(), carried());
    float lit = 0.0;
    float total = 1e-5;
    for (int i = 0; i < 3; ++i) {
        vec3 L = pos[i] - P;
        float d2 = dot(L, L);
        float power = luminance(col[i]) / (1.0 + d2 / (lightRange * lightRange));
        lit += power * smoothstep(0.0, 0.2, dot(N, normalize(L)));
        total += power;
    }
    return lit / total;
}

void main() {
    vec3 N = normalize(v_normal);
    vec3 P = v_worldPos;
    vec3 V = normalize(u_cameraPosition - P);
    float C = lookupScale / max(characterHeight, 1e-3);
    float shadow = attachedShadow(P, N);

    vec3 env = indirectDiffuse(u_irradiance, N, P, cubeCentre, C) * (envShadowFloor + (1.0 - envShadowFloor) * shadow);
    vec3 direct = roomLightsDiffuse(P, N) + pointDiffuse(carriedPos, carried(), P, N);
    vec3 diffuseLight = indirectAmount * env + directAmount * direct;
    vec3 specLight = pointSpecular(light0Pos, light0(), P, N, V, specExponent)
                   + pointSpecular(light1Pos, light1(), P, N, V, specExponent)
                   + pointSpecular(carriedPos, carried(), P, N, V, specExponent);
    vec3 color = diffuseLight * diffuseColor + specLight * specColor;

    if (characterView == 1) color = directAmount * direct * diffuseColor;
    else if (characterView == 2) color = indirectAmount * env * diffuseColor;
    if (characterView == 3) {
        fragColor = vec4(0.5 + 0.5 * normalize(indirectSampleVector(N, P, cubeCentre, C)), 1.0);
    } else if (characterView == 4) {
        fragColor = vec4(vec3(shadow), 1.0);
    } else {
        fragColor = toDisplay(color);
    }
}
