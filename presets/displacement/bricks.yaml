effect: displacement
version: 1
description: "A brick wall seen at 55 degrees: bricks occlude the mortar and cast shadows into it"
values:
  heightField: 0
  viewAngle: 55.0
  method: 0
