out vec4 fragColor;
uniform vec3 lightColor = vec3(1.0, 0.88, 0.72);  // @color @group("Light") @label("Colour")
void main() { fragColor = vec4(lightColor, 1.0); }
