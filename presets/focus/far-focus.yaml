effect: focus
version: 1
description: Focus pulled to the last mannequin; everything nearer is in the near layer and blurred
uses:
  dof: portrait-lens
values:
  focusDistance: 17.5
  zSplit: 15.0
  nearSpread: 3.0
