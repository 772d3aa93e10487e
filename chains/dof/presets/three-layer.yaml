effect: dof
version: 1
description: The talk's third layer, blurred objects in front of sharp ones
values:
  threeLayer: true
  frontSpread: 2.5
