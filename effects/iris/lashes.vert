// Eyelashes: a ribbon card along each lid margin, cut into strands by lashes.frag. The plane mesh's
// x runs along the lids (its first half the upper lid left to right, the second half the lower
// lid back, so the two meet at the outer corner), its z along the lash: out of the lid along the
// skin's normal, curling away from the opening. Drawn by the camera and (SHADOW_PASS) by the spot,
// so the lashes shadow the eyeball.
#include "glsl/face.glsl"
#include "glsl/lights.glsl"

in vec3 a_position;
uniform mat4 u_viewProjection;

uniform bool showLashes = true;   // @group("Face")
uniform float lashLength = 0.2;   // @range(0, 0.4) @group("Face") @tip("Length of the upper lashes (the lower ones: 0.4 of it)")
uniform float lashCurl = 0.5;     // @range(0, 1) @group("Face") @tip("How far the lashes curl away from the eye")

out vec3 v_worldPos;
out vec2 v_lash;  // along the lid (0..1, corner to corner), along the lash (0 root .. 1 tip)
flat out float v_upper;
flat out mat4 v_spotVP;
flat out vec4 v_spotAxisOuter;
flat out float v_spotInner;

void main() {
    float u = a_position.x + 0.5, v = a_position.z + 0.5;  // the plane's size is 1
    float upper = u <= 0.5 ? 1.0 : 0.0;
    float k = upper > 0.5 ? 2.0 * u : 2.0 - 2.0 * u;
    float x = (2.0 * k - 1.0) * lidWidth * 0.96;
    vec2 e = lidEdges(x, lidHeights());
    vec2 root = vec2(x, upper > 0.5 ? e.x : e.y);
    vec3 away = vec3(0.0, upper > 0.5 ? 1.0 : -1.0, 0.0);
    float len = lashLength * (upper > 0.5 ? 1.0 : 0.4) * pow(sin(3.14159265 * k), 0.6) * (showLashes ? 1.0 : 0.0);
    vec3 n = faceNormal(root);
    v_worldPos = vec3(root, faceHeight(root)) + len * (v * normalize(n + 0.4 * away) + lashCurl * v * v * away);
    v_lash = vec2(k, v);
    v_upper = upper;
    v_spotVP = spotViewProjection();
    v_spotAxisOuter = spotAxisOuter();
    v_spotInner = spotInner();
#ifdef SHADOW_PASS
    gl_Position = v_spotVP * vec4(v_worldPos, 1.0);
#else
    gl_Position = u_viewProjection * vec4(v_worldPos, 1.0);
#endif
}
