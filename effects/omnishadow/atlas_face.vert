// One face of the virtual cube, drawn into its viewport of the depth atlas. The projection is
// built here from the GL face table: x = s·sc, y = s·tc, w = ma, with s = 1 / tan(fov / 2); a
// field of view a little over 90° leaves a guard band around the 90° square the lookups use.
#include "omni.glsl"
#include "light.glsl"

in vec3 a_position;
uniform mat4 u_model;

/// @group("Atlas") @range(88, 100) @step(0.01) @label("Face FOV (degrees)")
/// @tip("Matches k when tan(fov/2) = 1/k: 90.634° for k = 0.989")
uniform float atlasFov = 90.6337;

#ifndef FACE
#define FACE 0
#endif

void main() {
    vec3 L = (u_model * vec4(a_position, 1.0)).xyz - SHADOW_LIGHT_POS;
    vec3 c = faceCoords(FACE, L);
    float s = 1.0 / tan(radians(atlasFov) * 0.5);
    float n = SHADOW_NEAR, f = SHADOW_FAR;
    gl_Position = vec4(s * c.x, s * c.y, (f + n) / (f - n) * c.z - 2.0 * f * n / (f - n), c.z);
}
