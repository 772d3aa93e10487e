out vec4 fragColor;
uniform sampler2D u_acc;
uniform int u_iteration;
void main() {
    vec4 prev = texelFetch(u_acc, ivec2(gl_FragCoord.xy), 0);
    fragColor = vec4(prev.r + 1.0, float(u_iteration), prev.b + float(u_iteration), prev.a);
}
