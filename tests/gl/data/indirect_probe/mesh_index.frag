// Test-only: u_meshIndex as a colour.
out vec4 fragColor;
uniform int u_meshIndex;

void main() {
    fragColor = vec4(float(u_meshIndex));
}
