// Skin: wrapped diffuse from the key light, with the scalp tinted by the hair colour map so
// thin spots read as hair roots rather than bare skin.
#include "common/light.glsl"
#include "common/osm.glsl"

uniform sampler2D osm0;  // @group("Bound textures")
uniform sampler2D osm1;  // @group("Bound textures")
uniform sampler2D osm2;  // @group("Bound textures")
uniform sampler2D osm3;  // @group("Bound textures")

in vec3 v_worldPos;
in vec3 v_normal;
in vec2 v_uv;
uniform sampler2D lunaColour;  // @group("Bound textures")
uniform sampler2D lunaDensity;  // @group("Bound textures")
uniform sampler2D mikeColour;  // @group("Bound textures")
uniform sampler2D mikeDensity;  // @group("Bound textures")
uniform bool beard = false;  // @group("Scene") @label("Mad Mod Mike's beard (off: Luna's hair)")
uniform vec3 skinColor = vec3(0.85, 0.62, 0.5);  // @color @group("Skin")
uniform float rootTint = 0.6;                   // @range(0, 1) @group("Skin") @label("Scalp tint under hair")
out vec4 fragColor;

float hairShadow(vec3 world) {
    vec3 p = world + normalize(lightDir) * shadowBias;
    return exp(-shadowDensity * opacityAt(osm0, osm1, osm2, osm3, p, lightDir));
}

void main() {
    vec3 n = normalize(v_normal);
    float wrap = max(0.0, (dot(n, normalize(lightDir)) + 0.3) / 1.3);
    float density = beard ? texture(mikeDensity, v_uv).r : texture(lunaDensity, v_uv).r;
    vec3 hair = beard ? texture(mikeColour, v_uv).rgb : texture(lunaColour, v_uv).rgb;
    float under = clamp(density * 2.0, 0.0, 1.0) * rootTint;
    vec3 albedo = mix(skinColor, hair, under);
    fragColor = vec4(albedo * (ambient + wrap * lightColor * hairShadow(v_worldPos)), 1.0);
}
