effect: displacement
version: 1
description: "Bricks as a floor at 78 degrees: 16 iterations visibly run out far away"
values:
  heightField: 0
  viewAngle: 78.0
  method: 0
  iterations: 16
