effect: iris
version: 1
description: Hazel iris looking up and to the left, no veins
values:
  irisColor: [0.1, 0.1, 0.03]
  irisInnerColor: [0.2, 0.09, 0.02]
  irisRimColor: [0.03, 0.02, 0.008]
  pupilRadius: 0.24
  gaze: [-18.0, 12.0]
  showVeins: false
