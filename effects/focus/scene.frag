// The focus scene: mannequins in a row on a checkered floor, one key light, Blinn-Phong.
// Writes alpha 1 for geometry: the depth of field's third layer blurs the alpha too.
in vec3 v_worldPos;
in vec3 v_normal;
in vec2 v_uv;

uniform vec3 u_cameraPosition;
uniform int u_meshIndex;

/// @group("Scene") @label("Light direction")
uniform vec3 lightDir = vec3(-0.45, 0.8, 0.4);
/// @group("Scene") @color @label("Floor A")
uniform vec3 floorA = vec3(0.72, 0.7, 0.66);
/// @group("Scene") @color @label("Floor B")
uniform vec3 floorB = vec3(0.16, 0.17, 0.2);
/// @group("Scene") @range(0.1, 4) @label("Checker size (m)")
uniform float checkerSize = 1.0;
/// @group("Scene") @range(2, 256) @log @label("Specular exponent")
uniform float shininess = 48.0;

out vec4 fragColor;

const vec3 PALETTE[6] = vec3[6](vec3(0.8, 0.25, 0.18), vec3(0.95, 0.7, 0.2), vec3(0.3, 0.7, 0.35),
                               vec3(0.25, 0.5, 0.9), vec3(0.65, 0.35, 0.85), vec3(0.9, 0.9, 0.92));

void main() {
    vec3 n = normalize(v_normal);
    vec3 l = normalize(lightDir);
    vec3 v = normalize(u_cameraPosition - v_worldPos);
    vec3 albedo;
    if (u_meshIndex == 0) {
        ivec2 cell = ivec2(floor(v_worldPos.xz / checkerSize));
        albedo = ((cell.x + cell.y) & 1) == 0 ? floorA : floorB;
    } else {
        albedo = PALETTE[(u_meshIndex - 1) % 6];
    }
    float diffuse = max(dot(n, l), 0.0);
    float spec = pow(max(dot(n, normalize(l + v)), 0.0), shininess) * (u_meshIndex == 0 ? 0.1 : 0.5);
    vec3 colour = albedo * (0.18 + 1.1 * diffuse) + vec3(spec * 1.4);
    fragColor = vec4(colour, 1.0);
}
