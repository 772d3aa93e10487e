effect: dof
version: 1
description: A fast portrait lens, 85 mm at f/1.4, with wider kernel rings
values:
  focalLength: 85.0
  fStop: 1.4
  farSpread: 1.5
  nearSpread: 1.5
