effect: lookdev
version: 1
description: Glossy white porcelain under a warm key
values:
  baseColor: [0.92, 0.91, 0.88]
  mapAmount: 0.0
  specExponent: 900.0
  specStrength: 1.4
  rimBias: 0.02
  rimScale: 0.8
  rimPower: 4.0
  keyColor: [1.0, 0.9, 0.78]
