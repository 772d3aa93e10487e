// Debug views drawn over the image: the whole depth atlas, one face of it with its guard band,
// or one face of the indirection cube as (u, v) colours. Off: every fragment is discarded.
#include "omni.glsl"
#include "cube.glsl"

in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_atlas;     // @hidden bound by the graph
uniform samplerCube u_ind32;   // @hidden bound by the graph

/// @enum(Off, Depth atlas, Atlas face, Indirection face) @group("Debug") @label("Map view")
uniform int mapView = 0;
uniform int debugFace = 0;  // @range(0, 5) @group("Debug") @label("Face") @tip("+X, -X, +Y, -Y, +Z, -Z")
/// @group("Debug") @range(0.5, 10) @label("Depth range") @tip("Distance along the face axis shown as white")
uniform float debugRange = 5.0;

// Window depth back to the distance along the face axis (the inverse of depthRef).
float faceDistance(float depth) {
    float n = SHADOW_NEAR, f = SHADOW_FAR;
    float alpha = 0.5 * (f + n) / (f - n) + 0.5, beta = -f * n / (f - n);
    return beta / min(depth - alpha, -1e-7);
}

void main() {
    if (mapView == 0) discard;
    if (mapView == 3) {
        vec3 d = cubeFaceDirection(debugFace, v_uv);
        fragColor = vec4(texture(u_ind32, d).rg, 0.0, 1.0);
        return;
    }
    vec2 uv = v_uv;
    if (mapView == 2) {
        vec2 tile = vec2(float(debugFace % 3), float(debugFace / 3));
        uv = (tile + v_uv) * FACE_SIZE / ATLAS_SIZE;
    }
    float depth = texture(u_atlas, uv).r;
    float g = depth >= 1.0 ? 1.0 : clamp(faceDistance(depth) / debugRange, 0.0, 1.0);
    vec3 c = vec3(g);
    if (mapView == 2) {  // the guard band, tinted: lookups never reach it, PCF taps may
        vec2 a = abs(v_uv * 2.0 - 1.0);
        if (max(a.x, a.y) > atlasFactor) c *= vec3(1.0, 0.55, 0.4);
    }
    fragColor = vec4(pow(c, vec3(1.0 / 2.2)), 1.0);
}
