// The lash strands into the spot's shadow map: depth only.
#include "glsl/lashes.glsl"

in vec2 v_lash;
flat in float v_upper;

void main() {
    if (strand(v_lash, v_upper) < 0.0) discard;
}
