// Test-only: the blurred cube unwrapped to latitude-longitude (the effect's 2d output).
in vec2 v_uv;
out vec4 fragColor;
uniform samplerCube u_cube;

void main() {
    float lon = (v_uv.x * 2.0 - 1.0) * 3.14159265;
    float lat = (v_uv.y - 0.5) * 3.14159265;
    fragColor = texture(u_cube, vec3(cos(lat) * sin(lon), sin(lat), cos(lat) * cos(lon)));
}
