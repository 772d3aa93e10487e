// The skin around the eye: wrap-lit with the eye's lights and spot shadow, pink at the lid margins,
// a soft crease above the upper lid, darker towards the corners of the socket.
#include "glsl/face.glsl"
#include "glsl/lights.glsl"
#include "glsl/shadow.glsl"
#include "glsl/tonemap.glsl"

in vec3 v_worldPos;
flat in mat4 v_spotVP;  // uniform terms, built per vertex (face.vert)
flat in vec4 v_spotAxisOuter;
flat in float v_spotInner;
layout(location = 0) out vec4 fragColor;     // HDR
layout(location = 1) out vec4 displayColor;  // tone mapped

uniform vec3 u_cameraPosition;

uniform vec3 skinColor = vec3(0.42, 0.22, 0.15);    // @color @group("Face")
uniform vec3 lidMarginColor = vec3(0.4, 0.1, 0.08);  // @color @group("Face") @label("Lid margin colour")
uniform float skinWrap = 0.45;  // @range(0, 1) @group("Face") @tip("Wrap diffuse of the skin: light bleeds past the terminator")

void main() {
    vec2 xy = v_worldPos.xy;
    float inside = openingInside(xy);
    if (inside > 0.0 || !showFace) discard;  // (showFace also gates the mesh: drawn only while on)
    vec3 N = faceNormal(xy);  // per fragment: the steep lid-to-face blend is finer than the grid
    vec3 V = normalize(u_cameraPosition - v_worldPos);
    float margin = smoothstep(-0.06, 0.0, inside);
    float foldHeight = upperLid + 0.22 + 0.6 * (lidHeights().x - upperLid);  // the crease follows the lid, less
    float fold = (xy.y - foldHeight * clamp(1.0 - xy.x * xy.x, 0.0, 1.0)) / 0.06;
    float crease = exp(-fold * fold)
                 * smoothstep(1.3, 0.4, abs(xy.x));
    vec3 kd = mix(skinColor, lidMarginColor, margin) * (1.0 - 0.35 * crease);
    float shadow = spotShadow(v_spotVP, v_worldPos + 0.01 * N);  // normal offset against acne
    vec3 L;
    vec3 spot = spotRadiance(v_worldPos, v_spotAxisOuter, v_spotInner, L);
    // the skin wraps light further than the eye: its own wrap replaces the eye's for the diffuse
    vec3 color = kd * ambient
               + spot * (kd * max(0.0, (dot(N, L) + skinWrap) / (1.0 + skinWrap)) * shadow
                         + 0.04 * blinn(N, L, V, 24.0) * shadow);
    vec3 L1 = normalize(point1Position - v_worldPos);
    vec3 L2 = normalize(point2Position - v_worldPos);
    color += point1Color * kd * max(0.0, (dot(N, L1) + skinWrap) / (1.0 + skinWrap));
    color += point2Color * kd * max(0.0, (dot(N, L2) + skinWrap) / (1.0 + skinWrap));
    color *= mix(0.35, 1.0, smoothstep(1.9, 0.6, length(xy * vec2(0.8, 1.0))) * 0.6 + 0.4);
    if (debugView != 0) color = vec3(0.08) * (0.5 + 0.5 * N.z);
    fragColor = vec4(color, 1.0);
    displayColor = toneMap(color);
}
