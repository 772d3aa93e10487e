out vec4 fragColor;
uniform vec3 lightColor = vec3(1.0, 0.88, 0.72);  // @color @group("Light") @label("Colour")
uniform vec3 fillColor = vec3(0.62, 0.74, 1.0);   // @color @group("Fill light") @label("Colour")
void main() {
#ifdef FILL_LIGHT
    fragColor = vec4(fillColor, 1.0);
#else
    fragColor = vec4(lightColor, 1.0);
#endif
}
