// Test-only: lookups along short arcs that cross each of the 12 cube edges at right angles.
// Row = edge * 16 + position along the edge; column = angle 45 deg + (column - 23.5) * step
// between the edge's two major axes, so the crossing lies between columns 23 and 24.
out vec4 fragColor;
uniform samplerCube u_cube;
uniform float probeStepDegrees = 0.05;

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    int edge = px.y / 16;
    float along = (float(px.y % 16) + 0.5) / 16.0 * 1.8 - 0.9;
    int pair = edge / 4;  // axis pairs (x, y), (x, z), (y, z)
    int i = pair == 2 ? 1 : 0;
    int j = pair == 0 ? 1 : 2;
    int k = 3 - i - j;
    float si = (edge & 1) != 0 ? -1.0 : 1.0;
    float sj = (edge & 2) != 0 ? -1.0 : 1.0;
    float theta = radians(45.0 + (float(px.x) - 23.5) * probeStepDegrees);
    vec3 d = vec3(0.0);
    d[i] = si * cos(theta) * sqrt(2.0);
    d[j] = sj * sin(theta) * sqrt(2.0);
    d[k] = along;
    fragColor = vec4(texture(u_cube, d).rgb, 1.0);
}
