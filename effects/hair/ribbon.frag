// Hair: Kajiya-Kay diffuse and specular along the strand tangent, darker at the root.
#include "common/light.glsl"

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

void main() {
    vec3 T = normalize(v_tangent);
    vec3 L = normalize(lightDir), V = normalize(u_cameraPosition - v_worldPos);
    vec2 kk = kajiyaKay(T, L, V, hairKd, hairKs, hairShine);
    vec3 base = v_colour * hairTint * mix(1.0 - rootDarken, 1.0, v_t);
    fragColor = vec4(base * (ambient + kk.x * lightColor) + kk.y * lightColor, 1.0);
}
