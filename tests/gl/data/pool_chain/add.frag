out vec4 fragColor;
uniform sampler2D u_src;
void main() { fragColor = vec4(texelFetch(u_src, ivec2(gl_FragCoord.xy), 0).r + K, 0.0, 0.0, 1.0); }
