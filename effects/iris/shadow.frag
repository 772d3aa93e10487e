// Depth only; the eye opening lets the light through, as in the skin pass.
#include "glsl/face.glsl"

in vec3 v_worldPos;
in vec3 v_eyeDir;

void main() {
#if defined(EYEBALL)
    if (v_eyeDir.y > irisThreshold) discard;  // the cornea is clear
#elif !defined(OCCLUDER_MESH)
    if (openingInside(v_worldPos.xy) > 0.0) discard;
#endif
}
