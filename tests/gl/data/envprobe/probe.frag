// The environment at the direction of this pixel (from u_dirs), at mip level `level`.
out vec4 fragColor;
uniform sampler2D u_dirs;
uniform samplerCube u_env;
uniform float level = 0.0;  // @range(0, 5)
void main() {
    vec3 dir = texelFetch(u_dirs, ivec2(gl_FragCoord.xy), 0).xyz;
    fragColor = vec4(textureLod(u_env, dir, level).rgb, 1.0);
}
