effect: omnishadow
version: 1
description: The same light through a real depth cube (samplerCubeShadow), 4-tap PCF, for comparison
values:
  lightPos: [1.3, 1.0, 0.9]
  method: 1
  pcf: 1
