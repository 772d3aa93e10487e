effect: indirect
version: 1
description: A very large room - C = 2.5 / character height
values:
  lookupScale: 2.5
  indirectAmount: 0.25
