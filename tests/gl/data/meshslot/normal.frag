// The world normal as colour (alpha 1), so coverage and the normals of a loaded mesh are both seen.
in vec3 v_normal;
out vec4 fragColor;
void main() { fragColor = vec4(normalize(v_normal) * 0.5 + 0.5, 1.0); }
