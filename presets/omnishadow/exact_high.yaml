effect: omnishadow
version: 1
description: Exact in-shader indirection (no cube), 16-tap PCF, light high near the front wall
values:
  lightPos: [-0.5, 2.3, 1.2]
  method: 0
  indirection: 2
  pcf: 2
