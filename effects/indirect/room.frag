// The room seen by the camera: full diffuse texture, the two room lights, and the carried
// light darkened by the character's soft shadow from the blurred cube's alpha.
#include "lights.glsl"
#include "materials.glsl"
#include "indirect.glsl"
#include "display.glsl"

in vec3 v_worldPos;
in vec3 v_normal;
in vec2 v_uv;
flat in vec3 v_color;  // the material colour, picked per vertex (room.vert)
out vec4 fragColor;
uniform samplerCube u_irradiance;  // @hidden bound by the graph: the blurred cube

uniform vec3 roomAmbient = vec3(0.05, 0.05, 0.06);  // @color @group("Room") @tip("Stand-in for the room's own bounce light")
uniform float shadowAmount = 1.0;  // @range(0, 1) @group("Carried light") @label("Soft shadow strength")
/// @enum(Lit, Soft shadow, Albedo) @group("Debug") @label("Room view")
uniform int roomView = 0;

void main() {
    vec3 N = normalize(v_normal);
    vec3 albedo = texturedAlbedo(v_color, v_uv, 0.0);
    float shadow = mix(1.0, softShadow(u_irradiance, v_worldPos, carriedPos), shadowAmount);
    vec3 light = roomAmbient + roomLightsDiffuse(v_worldPos, N)
               + pointDiffuse(carriedPos, carried(), v_worldPos, N) * shadow;
    // one toDisplay for every view: llvmpipe runs both sides of a branch, even on a uniform
    vec3 shown = roomView == 2 ? albedo : albedo * light;
    fragColor = roomView == 1 ? vec4(vec3(shadow), 1.0) : toDisplay(shown);
}
