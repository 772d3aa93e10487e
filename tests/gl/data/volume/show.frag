in vec2 v_uv;
out vec4 fragColor;
uniform sampler3D u_vol;
void main() {
    vec4 sum = vec4(0.0);
    for (int z = 0; z < 4; ++z) sum += texture(u_vol, vec3(v_uv, (float(z) + 0.5) / 4.0));
    fragColor = vec4(sum.xyz / vec3(32.0, 24.0, 12.0), 1.0);
}
