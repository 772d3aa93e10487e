effect: suit
version: 1
description: Polished chrome, a near-perfect mirror of the studio with tight highlights
values:
  baseColor: [0.05, 0.05, 0.06]
  diffuseAmount: 0.05
  ambientColor: [0.0, 0.0, 0.0]
  bumpStrength: 0.4
  spec1Strength: 0.2
  spec1Exponent: 48.0
  noiseAmount: 0.2
  metalColor: [0.95, 0.96, 1.0]
  spec2Strength: 4.0
  spec2Exponent: 600.0
  layerRatio: 0.3
  layer2Bump: 0.1
  reflectColor: [0.95, 0.95, 0.97]
  reflectBias: 0.75
  reflectScale: 0.25
  reflectPower: 3.0
  reflectBlur: 0.0
  maskStrength: 0.3
  lightingAmount: 0.1
