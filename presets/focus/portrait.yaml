effect: focus
version: 1
description: Near focus on the first mannequin; the row behind melts away
uses:
  dof: portrait-lens
values:
  focusDistance: 3.95
  zSplit: 4.8
