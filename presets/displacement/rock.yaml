effect: displacement
version: 1
description: "Ridged rock, a deeper relief, light from the side"
values:
  heightField: 2
  viewAngle: 50.0
  method: 0
  bumpDepth: 0.08
  lightDirection: [-0.8, 0.35, 0.45]
