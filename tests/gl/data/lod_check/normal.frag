// Test-only: the interpolated world normal, alpha 1 where the mesh covers the pixel.
in vec3 v_normal;
out vec4 fragColor;

void main() {
    fragColor = vec4(normalize(v_normal), 1.0);
}
