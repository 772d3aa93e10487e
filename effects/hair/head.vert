// The head, placed from the deformed surface the deform pass wrote (one texel per vertex).
#include "common/rig.glsl"

in vec2 a_uv;
uniform sampler2D skinPos;  // @group("Bound textures")
uniform sampler2D skinNrm;  // @group("Bound textures")
uniform mat4 u_viewProjection;

out vec3 v_worldPos;
out vec3 v_normal;
out vec2 v_uv;

void main() {
    ivec2 t = vertexTexel(gl_VertexID);
    v_worldPos = texelFetch(skinPos, t, 0).xyz;
    v_normal = texelFetch(skinNrm, t, 0).xyz;
    v_uv = a_uv;
    gl_Position = u_viewProjection * vec4(v_worldPos, 1.0);
}
