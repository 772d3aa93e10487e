// Test-only: coverage of the two renders side by side in R and G (a glance; the test reads the passes).
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_full;
uniform sampler2D u_lod;

void main() {
    fragColor = vec4(texture(u_full, v_uv).a, texture(u_lod, v_uv).a, 0.0, 1.0);
}
