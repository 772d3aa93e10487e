effect: iris
version: 1
description: Clear blue iris with a grey collarette, straight gaze
values:
  irisColor: [0.05, 0.2, 0.5]
  irisInnerColor: [0.2, 0.24, 0.26]
  irisRimColor: [0.01, 0.02, 0.05]
  pupilRadius: 0.3
