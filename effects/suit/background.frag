// Suit background: the same static cube the suit reflects, dimmed and blurred so the figure reads.
#include "common/suit_env.glsl"

in vec2 v_uv;
out vec4 fragColor;

uniform mat4 u_viewInverse;
uniform mat4 u_projectionInverse;

uniform float backgroundLevel = 0.4;   // @group("View") @range(0, 2) @tip("Brightness of the cube behind the suit")
uniform float backgroundBlur = 2.0;    // @group("View") @range(0, 7) @tip("Mip level of the background lookup")

void main() {
    vec4 clip = u_projectionInverse * vec4(v_uv * 2.0 - 1.0, 1.0, 1.0);
    vec3 dir = normalize((u_viewInverse * vec4(clip.xyz / clip.w, 0.0)).xyz);
    vec3 env = textureLod(envMap, dir, backgroundBlur).rgb * envExposure * backgroundLevel;
    fragColor = vec4(filmic(env * exposure), 1.0);
}
