// A small emissive sphere where a shadowed light is (the fill light's pass defines FILL_LIGHT).
#include "light.glsl"
in vec3 a_position;
uniform mat4 u_viewProjection;
uniform float lampRadius = 0.05;  // @range(0, 0.2) @group("Light") @label("Marker radius") @tip("0 hides it")
void main() {
    gl_Position = u_viewProjection * vec4(SHADOW_LIGHT_POS + lampRadius * a_position, 1.0);
}
