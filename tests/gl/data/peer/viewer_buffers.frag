// glslViewer multipass: BUFFER_0 accumulates, the main pass shows it.
#ifdef GL_ES
precision highp float;
#endif
uniform sampler2D u_buffer0;
uniform vec2 u_resolution;
uniform float u_time;

void main() {
    vec2 st = gl_FragCoord.xy / u_resolution;
#ifdef BUFFER_0
    vec4 prev = texture2D(u_buffer0, st);
    gl_FragColor = vec4(prev.x + 1.0, u_time, u_resolution);
#else
    gl_FragColor = vec4(texture2D(u_buffer0, st).x / 255.0, 0.0, 0.0, 1.0);
#endif
}
