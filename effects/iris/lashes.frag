// Eyelash strands (glsl/lashes.glsl), wrap-lit and shadowed like the skin; lashes_shadow.frag
// casts them into the spot's shadow map.
#include "glsl/lashes.glsl"
#include "glsl/lights.glsl"
#include "glsl/shadow.glsl"
#include "glsl/tonemap.glsl"

in vec3 v_worldPos;
in vec2 v_lash;
flat in float v_upper;
flat in mat4 v_spotVP;
flat in vec4 v_spotAxisOuter;
flat in float v_spotInner;
layout(location = 0) out vec4 fragColor;     // HDR
layout(location = 1) out vec4 displayColor;  // tone mapped

uniform vec3 u_cameraPosition;
uniform vec3 lashColor = vec3(0.02, 0.012, 0.01);  // @color @group("Face")

void main() {
    if (strand(v_lash, v_upper) < 0.0) discard;
    vec3 V = normalize(u_cameraPosition - v_worldPos);
    vec3 L;
    vec3 spot = spotRadiance(v_worldPos, v_spotAxisOuter, v_spotInner, L);
    float shadow = spotShadowBilinear(v_spotVP, v_worldPos);
    // a thin fibre: lit from any side (wrap 1), a faint sheen
    vec3 color = lashColor * (ambient + spot * 0.5 * shadow + 0.5 * (point1Color + point2Color))
               + 0.05 * spot * shadow * blinn(V, L, V, 8.0);
    if (debugView != 0) color = vec3(0.03);
    fragColor = vec4(color, 1.0);
    displayColor = toneMap(color);
}
