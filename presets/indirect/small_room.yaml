effect: indirect
version: 1
description: A small room, as in the talk's demo - C = 7 / character height
values:
  lookupScale: 7.0
  indirectAmount: 0.25
