// The opacity shadow map pass: every hair fragment seen from the light adds its alpha to the
// slices beyond it (additive blending into four RGBA targets, sixteen slices).
#include "common/osm.glsl"

in float v_lightDepth;
uniform float shadowAlpha = 0.12;  // @range(0, 1) @group("Shadow") @label("Opacity per hair fragment")
layout(location = 0) out vec4 slice0;
layout(location = 1) out vec4 slice1;
layout(location = 2) out vec4 slice2;
layout(location = 3) out vec4 slice3;

void main() { sliceContributions(v_lightDepth, shadowAlpha, slice0, slice1, slice2, slice3); }
