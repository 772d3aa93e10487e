effect: suit
version: 1
description: Midnight-blue hero suit, silver inlays under a satin top coat
values:
  baseColor: [0.12, 0.17, 0.36]
  spec1Exponent: 16.0
  spec2Exponent: 160.0
  layerRatio: 0.8
  reflectBias: 0.15
  reflectScale: 0.9
  reflectPower: 3.0
  falloffMode: Tuned
  viewMode: Final
