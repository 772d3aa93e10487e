// Depth layers for the thickness (talk: "thickness map").
//   method A (single layer): front_a keeps the nearest front face, back_a the farthest back
//     face (depth tests do the picking); thickness = back - front.
//   method B (all layers, SIGNED): every face is blended ONE + ONE, front faces subtracted and
//     back faces added, so each closed surface a ray crosses adds its chord.
// Distances are stored relative to a reference (the bounding-sphere centre) so that fp16
// targets keep 11 significant bits of the thickness rather than of the distance to the eye.
// CHANNEL 1 writes G: the bones pass shares this shader and its own channel of the target.
#include "common/scene.glsl"

#ifndef CHANNEL
#define CHANNEL 0
#endif

in vec3 v_worldPos;
out vec4 fragColor;

/// @group("Thickness") @label("Reference centre") @range(-4, 4)
/// @tip("Bounding-sphere centre of the body: distances are stored relative to it so that fp16 keeps its precision")
uniform vec3 referenceCentre = vec3(0.0, 0.0, 0.0);

void main() {
    float d = rayDistance(v_worldPos) - rayDistance(referenceCentre);
#ifdef SIGNED
    d = gl_FrontFacing ? -d : d;
#endif
#if CHANNEL == 1
    fragColor = vec4(0.0, d, 0.0, 0.0);
#else
    fragColor = vec4(d, 0.0, 0.0, 0.0);
#endif
}
