effect: iris
version: 1
description: The iris texture slot (textures/iris.png, or any photographed iris) instead of the procedural pattern
values:
  useIrisMap: true
  irisMapPupil: 0.3
  pupilRadius: 0.34
