#include "display.glsl"

in vec3 v_color;
out vec4 fragColor;

void main() {
    fragColor = toDisplay(v_color);
}
