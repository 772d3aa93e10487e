effect: iris
version: 1
description: Hazel iris looking up and to the left, no veins
values:
  irisColor: [0.42, 0.30, 0.12]
  irisRimColor: [0.10, 0.07, 0.03]
  pupilRadius: 0.24
  gaze: [-18.0, 12.0]
  showVeins: false
