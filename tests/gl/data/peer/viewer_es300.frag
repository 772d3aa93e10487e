#version 300 es
precision highp float;
uniform vec2 u_resolution;
uniform vec4 u_mouse;
in vec2 v_texcoord;
out vec4 fragColor;
void main() {
    fragColor = vec4(v_texcoord, u_mouse.z / 255.0, 1.0);
}
