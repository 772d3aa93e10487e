effect: translucency
version: 1
description: "Skin: a hand against a bright light, thin flesh pale orange, thick flesh deep red, bones and veins showing"
values:
  allLayers: false
  rampSet: Skin
  thicknessMin: 0.0
  thicknessMax: 0.28
  translucency: 0.95
  influencePower: 4.0
  wrapShiftAmount: 0.3
  brightDiffuse: 1.0
  boneStrength: 0.5
  boneMax: 0.08
  veinStrength: 0.8
  veinTiling: [1.0, 1.0]
  surfaceColor: [0.78, 0.55, 0.45]
  lightPosition: [0.1, 0.5, -2.6]
  lightIntensity: 3.0
  glowRadius: 0.5
