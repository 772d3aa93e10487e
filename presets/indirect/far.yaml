effect: indirect
version: 1
description: Infinitely far environment - the lookup uses the normal alone (C = 0)
values:
  lookupScale: 0.0
  indirectAmount: 0.25
