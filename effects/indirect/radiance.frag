// Radiance cube [talk]: the room without the character, seen from the cube centre, with a
// cheap shader: the main diffuse texture (mip bias > 1), N.L from the two point lights, no
// specular, and brightness falling from 100% near the centre to about 20% far away.
#include "lights.glsl"
#include "materials.glsl"
#include "indirect.glsl"

in vec3 v_worldPos;
in vec3 v_normal;
in vec2 v_uv;
out vec4 fragColor;

uniform int u_meshIndex;  // of the draw list [shelf, table, toolbox, room]: furniture first (effect.yaml)

uniform float mipBias = 1.5;        // @range(0, 4) @group("Cube") @label("Texture mip bias")
uniform float attNear = 0.5;        // @range(0, 5) @group("Cube") @tip("Distance from the centre still at 100%")
uniform float attFarDistance = 3.0; // @range(0.5, 10) @group("Cube") @tip("Distance from the centre at the far level")
uniform float attFar = 0.2;         // @range(0, 1) @group("Cube") @label("Far attenuation")
uniform float radianceGain = 6.0;   // @range(0, 8) @group("Cube") @tip("Brighten the cube to emphasise the effect")

void main() {
    vec3 N = normalize(v_normal);
    vec3 albedo = surfaceAlbedo(u_meshIndex == 3 ? 0 : u_meshIndex + 1, N, v_uv, mipBias);  // materials.glsl's numbering
    float dist = length(v_worldPos - cubeCentre);
    float att = mix(1.0, attFar, clamp((dist - attNear) / max(attFarDistance - attNear, 1e-4), 0.0, 1.0));
    fragColor = vec4(albedo * roomLightsDiffuse(v_worldPos, N) * att * radianceGain, 1.0);
}
