effect: iris
version: 1
description: Key spot from the left, grazing the lids; the lid shadow falls across the iris
values:
  spotPosition: [-4.8, 2.2, 2.2]
  spotAngle: 18.0
  spotIntensity: 2.2
  point1Color: [0.05, 0.06, 0.08]
  point2Color: [0.06, 0.04, 0.03]
