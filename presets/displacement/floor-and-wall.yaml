effect: displacement
version: 1
description: "A brick floor at 78 degrees meeting a brick wall at its far edge"
values:
  heightField: 0
  viewAngle: 78.0
  showWall: true
