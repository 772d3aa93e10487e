// r + 1; g counts the ping-pong iterations seen (u_iteration + 1 summed).
out vec4 fragColor;
uniform sampler2D u_src;
uniform int u_iteration;
void main() {
    vec4 prev = texelFetch(u_src, ivec2(gl_FragCoord.xy), 0);
    fragColor = vec4(prev.r + 1.0, prev.g + float(u_iteration + 1), 0.0, 1.0);
}
