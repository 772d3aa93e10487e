effect: suit
version: 1
description: Gold leaf, warm crinkled foil with sparkling high-frequency glints
values:
  baseColor: [0.55, 0.36, 0.08]
  diffuseAmount: 0.5
  bumpStrength: 1.5
  spec1Strength: 0.5
  noiseAmount: 1.6
  noiseFrequency: 40.0
  metalColor: [1.0, 0.78, 0.35]
  spec2Strength: 3.0
  spec2Exponent: 256.0
  reflectColor: [1.0, 0.76, 0.33]
  reflectBias: 0.55
  reflectScale: 0.6
  reflectPower: 2.5
  reflectBlur: 1.0
  layerRatio: 0.45
  envExposure: 1.3
