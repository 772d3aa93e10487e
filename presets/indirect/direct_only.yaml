effect: indirect
version: 1
description: For comparison - the same lights with the indirect term removed (the unlit side goes black)
values:
  lookupScale: 7.0
  directAmount: 0.75
  indirectAmount: 0.0
