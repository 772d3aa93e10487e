// Near layer, first step [talk]: the blurred far layer upsampled as a full-screen quad, at depth
// 1.0, so that near geometry (depth test LESS) covers it and the near blur can tell it apart.
uniform sampler2D u_farBlur;
uniform vec2 u_resolution;

out vec4 fragColor;

void main() {
    fragColor = texture(u_farBlur, gl_FragCoord.xy / u_resolution);
    gl_FragDepth = 1.0;
}
