effect: translucency
version: 1
description: "Oracle: unit sphere (50x50) at the origin, orthographic camera down -z over [-1.25, 1.25], method B; thickness = 2 sqrt(1 - r^2)"
values:
  oracleSphere: true
  allLayers: true
  referenceCentre: [0.0, 0.0, 0.0]
  lightPosition: [0.0, 0.0, -4.0]
  lightPillar: false
  thicknessMax: 2.0
