#ifdef GL_ES
precision mediump float;
#endif

uniform vec2 u_resolution;
uniform vec2 u_mouse;
uniform float u_time;
uniform float u_delta;
uniform sampler2D u_tex0;
uniform vec2 u_tex0Resolution;
// #include "lygia/not/here.glsl"
varying vec2 v_texcoord;

void main() {
    vec4 t = texture2D(u_tex0, v_texcoord);
    gl_FragColor = vec4(u_mouse / 255.0, u_delta * 10.0, u_tex0Resolution.x / 255.0);
    if (v_texcoord.x > 0.5) gl_FragColor = vec4(t.rgb, v_texcoord.y);
}
