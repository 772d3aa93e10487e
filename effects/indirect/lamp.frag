#include "display.glsl"

in vec3 g_color;
out vec4 fragColor;

void main() {
    fragColor = toDisplay(g_color);
}
