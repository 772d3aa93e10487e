effect: iris
version: 1
description: "Dilated pupil (dark room): the fibres compress towards the limbus"
values:
  pupilRadius: 0.62
  spotIntensity: 1.0
  exposure: 0.5
