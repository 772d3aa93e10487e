// Parameters read by both the shading and the composite pass (one declaration, one slider).
#pragma once

/// @group("Translucency") @range(0, 1) @label("Thin limit (world units)")
/// @tip("Thickness mapped to the thin end of the ramp")
uniform float thicknessMin = 0.0;
/// @group("Translucency") @range(0.05, 2) @label("Thick limit (world units)")
/// @tip("Thickness mapped to the thick end of the ramp; the hand's thickest part (the palm) measures 0.28")
uniform float thicknessMax = 0.28;
/// @group("Bones") @range(0.01, 1) @label("Bone thickness for full shadow")
uniform float boneMax = 0.08;

/// @group("Debug") @label("View")
/// @enum(Final, "Thickness (raw)", "Thickness (blurred)", "Bones (blurred)", Ramp, Influence, Veins, Surface, Translucent)
uniform int debugView = 0;

const int VIEW_FINAL = 0;
const int VIEW_THICKNESS = 1;
const int VIEW_BLURRED = 2;
const int VIEW_BONES = 3;
const int VIEW_RAMP = 4;
const int VIEW_INFLUENCE = 5;
const int VIEW_VEINS = 6;
const int VIEW_SURFACE = 7;
const int VIEW_TRANSLUCENT = 8;
