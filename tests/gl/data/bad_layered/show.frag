in vec2 v_uv;
out vec4 fragColor;
uniform samplerCube u_env;
void main() { fragColor = texture(u_env, vec3(v_uv * 2.0 - 1.0, 1.0)); }
