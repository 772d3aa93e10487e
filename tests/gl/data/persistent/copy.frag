out vec4 fragColor;
uniform sampler2D u_src;
void main() { fragColor = texelFetch(u_src, ivec2(gl_FragCoord.xy), 0); }
