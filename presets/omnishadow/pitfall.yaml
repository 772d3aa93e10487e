effect: omnishadow
version: 1
description: Seamless cube filtering left on - the indirection lookup mixes atlas coordinates of two faces, garbage lines at face borders
values:
  lightPos: [0.2, 2.6, -0.9]
  method: 0
  indirection: 1
  pcf: 0
  seamlessLookup: true
