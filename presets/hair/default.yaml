effect: hair
version: 1
description: "Luna's styled hair: dense hairline, sparse crown, head at rest"
values:
  beard: false
