effect: dof
version: 1
description: Near layer drawn with LESS_EQUAL, the seam the talk warns about
values:
  seamLessEqual: true
