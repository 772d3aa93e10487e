// Hair: Kajiya-Kay diffuse and specular along the strand tangent, darker at the root.
#include "common/light.glsl"
#include "common/osm.glsl"

uniform sampler2D osm0;
uniform sampler2D osm1;
uniform sampler2D osm2;
uniform sampler2D osm3;

in vec3 v_tangent;
in vec3 v_worldPos;
in vec3 v_colour;
in float v_t;
uniform vec3 u_cameraPosition;
uniform float hairKd = 0.8;        // @range(0, 2) @group("Hair") @label("Diffuse Kd")
uniform float hairKs = 0.35;       // @range(0, 2) @group("Hair") @label("Specular Ks")
uniform float hairShine = 60.0;    // @range(1, 500) @log @group("Hair") @label("Specular exponent")
uniform vec3 hairTint = vec3(1.0); // @color @group("Hair")
uniform float rootDarken = 0.5;    // @range(0, 1) @group("Hair") @label("Root darkening")
out vec4 fragColor;

float hairShadow(vec3 world) {
    vec3 p = world + normalize(lightDir) * shadowBias;
    return exp(-shadowDensity * opacityAt(osm0, osm1, osm2, osm3, p, lightDir));
}

void main() {
    vec3 T = normalize(v_tangent);
    vec3 L = normalize(lightDir), V = normalize(u_cameraPosition - v_worldPos);
    vec2 kk = kajiyaKay(T, L, V, hairKd, hairKs, hairShine);
    vec3 base = v_colour * hairTint * mix(1.0 - rootDarken, 1.0, v_t);
    vec3 light = lightColor * hairShadow(v_worldPos);
    fragColor = vec4(base * (ambient + kk.x * light) + kk.y * light, 1.0);
}
