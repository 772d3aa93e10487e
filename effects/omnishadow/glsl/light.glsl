// The shadowed point light, shared by the face passes (origin), the lookups and the lamp marker.
#ifndef OMNI_LIGHT_GLSL
#define OMNI_LIGHT_GLSL

/// @group("Light") @label("Position") @range(-2.4, 2.9) @step(0.01)
/// @tip("Drag it through the room: every shadow map is rendered from here each frame")
uniform vec3 lightPos = vec3(0.9, 2.1, 1.1);

#endif
