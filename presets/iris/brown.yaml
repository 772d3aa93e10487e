effect: iris
version: 1
description: Dark brown iris, faint fibres, looking slightly to the right
values:
  irisColor: [0.09, 0.045, 0.018]
  irisInnerColor: [0.16, 0.08, 0.025]
  irisRimColor: [0.015, 0.008, 0.004]
  fibreDetail: 64.0
  pupilRadius: 0.28
  gaze: [12.0, -4.0]
