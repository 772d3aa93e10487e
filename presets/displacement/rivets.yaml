effect: displacement
version: 1
description: "Riveted steel panels with grooved seams, traced through the distance volume"
values:
  heightField: 1
  viewAngle: 45.0
  method: 0
  specStrength: 0.9
  specExponent: 60.0
