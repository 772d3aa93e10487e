// The two shadowed point lights, shared by the face passes (origin), the lookups and the lamp markers.
#ifndef OMNI_LIGHT_GLSL
#define OMNI_LIGHT_GLSL

/// @group("Light") @label("Position") @range(-2.4, 2.9) @step(0.01)
/// @tip("Drag it through the room: every shadow map is rendered from here each frame")
uniform vec3 lightPos = vec3(0.9, 2.1, 1.1);
/// @group("Fill light") @label("Position") @range(-2.4, 2.9) @step(0.01)
/// @tip("The room's second point light: hard shadows from its own atlas and depth cube (no soft shadow)")
uniform vec3 fillPos = vec3(-1.5, 2.3, -1.9);

// The light a shadow pass draws from: the fill light's passes define FILL_LIGHT.
#ifdef FILL_LIGHT
#define SHADOW_LIGHT_POS fillPos
#else
#define SHADOW_LIGHT_POS lightPos
#endif

#endif
