out vec4 fragColor;
void main() { fragColor = vec4(VALUE, 0.0, 0.0, 1.0); }
