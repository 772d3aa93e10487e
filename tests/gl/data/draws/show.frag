// A picture of everything, for eyes: normals, the card, the atlas and the cull counts.
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_normals;
uniform sampler2D u_card;
uniform sampler2D u_atlas;
uniform sampler2D u_none;
uniform sampler2D u_back;
uniform sampler2D u_front;
void main() {
    vec3 n = texture(u_normals, v_uv).xyz * 0.5 + 0.5;
    float card = texture(u_card, v_uv).r;
    float atlas = texture(u_atlas, v_uv * 2.0 - vec2(1.0)).r / 6.0;
    float cull = (texture(u_none, v_uv).r + texture(u_back, v_uv).r + texture(u_front, v_uv).r) / 33.0;
    vec3 c = mix(n, vec3(1.0, 0.8, 0.2), card);
    if (v_uv.x > 0.5 && v_uv.y > 0.5) c = vec3(atlas);
    if (v_uv.x < 0.5 && v_uv.y < 0.5) c = mix(c, vec3(cull, 0.2, 1.0 - cull), 0.5);
    fragColor = vec4(c, 1.0);
}
