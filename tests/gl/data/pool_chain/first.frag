out vec4 fragColor;
void main() { fragColor = vec4(gl_FragCoord.x + K, 0.0, 0.0, 1.0); }  // a per-pixel start value
