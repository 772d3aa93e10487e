out vec4 fragColor;
uniform sampler2D u_acc;
void main() { fragColor = texelFetch(u_acc, ivec2(gl_FragCoord.xy), 0); }
