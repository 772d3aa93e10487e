effect: omnishadow
version: 1
description: The talk's hard shadow - virtual cube (depth atlas + RG16F indirection cube), 4-tap PCF, light low by the toolbox
values:
  lightPos: [1.3, 1.0, 0.9]
  method: 0
  indirection: 0
  pcf: 1
