// Composite: gain * blurred thickness, its square, the raw thickness; an int mode and a bool flip.
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_blur;
uniform sampler2D u_thick;
uniform float gain = 0.5;  // @range(0, 2)
uniform int mode = 0;      // @enum(Plain, Squared)
uniform bool flip = false;
void main() {
    float b = texture(u_blur, v_uv).r;
    float t = texelFetch(u_thick, ivec2(gl_FragCoord.xy), 0).r;
    float g = mode == 1 ? b * b : b;
    fragColor = vec4(gain * b, g, t, flip ? 1.0 - b : b);
}
