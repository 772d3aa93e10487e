effect: focus
version: 1
description: LESS_EQUAL in the near layer; the floor crossing the split keeps a sharp band
uses:
  dof: seam
values:
  focusDistance: 17.5
  zSplit: 8.6
