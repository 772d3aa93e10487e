effect: iris
version: 1
description: Blue-grey iris, the talk's cornea constants
values:
  irisThreshold: 0.805
  eta: 0.727
  specExponent: 4000.0
  specMultiplier: 6.0
  debugView: Final
