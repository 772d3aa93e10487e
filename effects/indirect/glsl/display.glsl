// Linear light to the 8-bit output.
#ifndef INDIRECT_DISPLAY_GLSL
#define INDIRECT_DISPLAY_GLSL

uniform float exposure = 1.0;  // @range(0.1, 4) @log @group("Output")

vec4 toDisplay(vec3 linear) {
    return vec4(pow(clamp(linear * exposure, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}

#endif
