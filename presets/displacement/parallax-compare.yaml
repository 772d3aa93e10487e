effect: displacement
version: 1
description: "The bricks floor of 'grazing' with parallax mapping (offset limiting): the relief swims and nothing occludes"
values:
  heightField: 0
  viewAngle: 78.0
  method: 1
