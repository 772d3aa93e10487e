out vec4 fragColor;
uniform sampler2D u_next;
uniform sampler2D u_acc;
uniform int u_frame;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 a = texelFetch(u_acc, p, 0);
    fragColor = vec4(texelFetch(u_next, p, 0).r, a.r, a.g, float(u_frame));
}
