effect: focus
version: 1
description: Third layer on, focus on the second mannequin; the first mannequin blurs over it
uses:
  dof: three-layer
values:
  focusDistance: 5.8
  fStop: 1.4
  frontSplit: 4.6
  zSplit: 7.5
