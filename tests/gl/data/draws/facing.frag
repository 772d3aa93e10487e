out vec4 fragColor;
void main() { fragColor = vec4(gl_FrontFacing ? 1.0 : 10.0, 0.0, 0.0, 1.0); }
