// Hair: Kajiya-Kay diffuse and specular along the strand tangent, darker at the root.
#include "common/light.glsl"
#include "common/osm.glsl"

uniform sampler2D osm0;  // @group("Bound textures")
uniform sampler2D osm1;  // @group("Bound textures")
uniform sampler2D osm2;  // @group("Bound textures")
uniform sampler2D osm3;  // @group("Bound textures")

in vec3 v_tangent;
in vec3 v_worldPos;
in vec3 v_colour;
in float v_t;
in float v_alpha;
uniform vec3 u_cameraPosition;
uniform float hairKd = 0.8;        // @range(0, 2) @group("Hair") @label("Diffuse Kd")
uniform float hairKs = 0.35;       // @range(0, 2) @group("Hair") @label("Specular Ks")
uniform float hairShine = 60.0;    // @range(1, 500) @log @group("Hair") @label("Specular exponent")
uniform vec3 hairTint = vec3(1.0); // @color @group("Hair")
uniform float rootDarken = 0.5;    // @range(0, 1) @group("Hair") @label("Root darkening")
uniform int hairModel = 0;         // @enum(KajiyaKay, Marschner) @group("Hair") @label("Shading model")
uniform float marschnerGain = 1.0; // @range(0, 8) @group("Hair") @label("Marschner intensity")
uniform sampler2D mTable;  // @group("Bound textures")
uniform sampler2D nTable;  // @group("Bound textures")
out vec4 fragColor;

// Marschner: S = sum_p M_p(theta_h) N_p(theta_d, phi) / cos^2(theta_d), times cos(theta_i) for the
// incoming light; M and N come from the tables (fxlab.scene.marschner), TT and TRT tinted by the colour.
vec3 marschner(vec3 T, vec3 L, vec3 V, vec3 colour) {
    float si = clamp(dot(L, T), -1.0, 1.0), sr = clamp(dot(V, T), -1.0, 1.0);
    vec4 m = texture(mTable, vec2(si, sr) * 0.5 + 0.5);
    vec3 lp = L - T * si, vp = V - T * sr;
    float cosPhi = dot(lp, vp) * inversesqrt(max(dot(lp, lp) * dot(vp, vp), 1e-8));
    float cosD = m.a;
    vec3 n = texture(nTable, vec2(cosPhi * 0.5 + 0.5, cosD)).rgb;
    vec3 s = vec3(m.r * n.r) + colour * (m.g * n.g) + colour * colour * (m.b * n.b);
    return s / max(cosD * cosD, 1e-3) * sqrt(max(0.0, 1.0 - si * si));
}

float hairShadow(vec3 world) {
    vec3 p = world + normalize(lightDir) * shadowBias;
    return exp(-shadowDensity * opacityAt(osm0, osm1, osm2, osm3, p, lightDir));
}

void main() {
    vec3 T = normalize(v_tangent);
    vec3 L = normalize(lightDir), V = normalize(u_cameraPosition - v_worldPos);
    vec3 base = v_colour * hairTint * mix(1.0 - rootDarken, 1.0, v_t);
    vec3 light = lightColor * hairShadow(v_worldPos);
    if (hairModel == 1) {
        fragColor = vec4(base * ambient + marschner(T, L, V, base) * light * marschnerGain, v_alpha);
        return;
    }
    vec2 kk = kajiyaKay(T, L, V, hairKd, hairKs, hairShine);
    fragColor = vec4(base * (ambient + kk.x * light) + kk.y * light, v_alpha);
}
