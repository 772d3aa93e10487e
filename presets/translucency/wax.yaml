effect: translucency
version: 1
description: "Wax: a candle-wax hand, light soaking deep into a creamy body and turning amber where thick; no bones or veins"
values:
  allLayers: false
  rampSet: Wax
  thicknessMin: 0.0
  thicknessMax: 0.3
  translucency: 0.9
  influencePower: 2.5
  wrapShiftAmount: 0.45
  brightDiffuse: 0.6
  boneStrength: 0.0
  veinStrength: 0.0
  surfaceColor: [0.86, 0.80, 0.62]
  ambientColor: [0.14, 0.13, 0.11]
  lightColor: [1.0, 0.88, 0.70]
  lightIntensity: 1.8
