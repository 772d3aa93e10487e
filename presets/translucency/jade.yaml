effect: translucency
version: 1
description: "Jade: a carved jade hand, dense green stone that only glows at its thinnest edges"
values:
  allLayers: false
  rampSet: Jade
  thicknessMin: 0.02
  thicknessMax: 0.2
  translucency: 0.8
  influencePower: 6.0
  wrapShiftAmount: 0.1
  brightDiffuse: 1.2
  boneStrength: 0.25
  veinStrength: 0.0
  surfaceColor: [0.20, 0.42, 0.28]
  ambientColor: [0.10, 0.13, 0.11]
  fillColor: [0.25, 0.28, 0.26]
  lightColor: [0.92, 1.0, 0.94]
  lightIntensity: 3.2
