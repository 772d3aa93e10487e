// Test-only: every surface shows its direction from the cube origin, so a read-back texel (or a
// lookup) can be compared with the direction it should stand for.
in vec3 v_worldPos;
out vec4 fragColor;
uniform vec3 probeOrigin = vec3(0.3, -0.2, 0.15);

void main() {
    fragColor = vec4(normalize(v_worldPos - probeOrigin), 1.0);
}
