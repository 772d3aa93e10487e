#version 330 core
out vec4 fragColor;
uniform float u_time;
uniform vec2 u_resolution;
uniform float radius = 0.3;   // @range(0.05, 1) @label("Radius")
uniform int shape = 1;        // @enum(Round, Square)
uniform bool pulse = true;
uniform vec4 tint = vec4(1.0, 0.6, 0.2, 1.0);  // @color
uniform vec2 center = vec2(0.5, 0.5);  // @range(0, 1)
void main() {
    vec2 uv = gl_FragCoord.xy / u_resolution;
    vec2 d = abs(uv - center);
    float r = shape == 0 ? length(d) : max(d.x, d.y);
    float k = pulse ? 0.75 + 0.25 * sin(u_time) : 1.0;
    fragColor = vec4(tint.rgb * smoothstep(radius, 0.0, r) * k, 1.0);
}
