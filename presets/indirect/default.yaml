effect: indirect
version: 1
description: Small room (the talk's Mad Mod Mike set-up), 75% direct and 25% indirect light
values:
  lookupScale: 7.0
  characterHeight: 1.8
  directAmount: 0.75
  indirectAmount: 0.25
  envShadowFloor: 0.8
  blurHalfAngle: 30.0
  blurTaps: 21
  mipBias: 1.5
  attFar: 0.2
