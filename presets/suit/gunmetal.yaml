effect: suit
version: 1
description: Dark brushed gunmetal, blurred reflections and a broad grey sheen
values:
  baseColor: [0.16, 0.17, 0.19]
  diffuseAmount: 0.5
  bumpStrength: 1.2
  spec1Strength: 0.6
  spec1Exponent: 24.0
  noiseAmount: 1.2
  metalColor: [0.55, 0.58, 0.62]
  spec2Strength: 2.0
  spec2Exponent: 96.0
  layerRatio: 0.5
  reflectColor: [0.55, 0.58, 0.62]
  reflectBias: 0.3
  reflectScale: 0.7
  reflectPower: 2.5
  reflectBlur: 3.5
  lightingAmount: 0.4
