effect: omnishadow
version: 1
description: Hard virtual-cube shadows of everything times the character's soft shadow, light overhead behind the character
values:
  lightPos: [0.2, 2.6, -0.9]
  method: 3
  pcf: 2
