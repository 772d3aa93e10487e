// Depth only; the eye opening lets the light through, as in the skin pass.
#include "glsl/face.glsl"

in vec3 v_worldPos;

void main() {
#ifndef OCCLUDER_MESH
    if (openingInside(v_worldPos.xy) > 0.0) discard;
#endif
}
