effect: focus
version: 1
description: The split pulled in front of the focus, so the sharp mannequin comes from the 0.71x far layer
uses:
  dof: portrait-lens
values:
  focusDistance: 8.6
  zSplit: 4.8
