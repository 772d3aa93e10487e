effect: hair
version: 1
description: "Luna's hair shaded with Marschner R, TT and TRT lobes from M and N tables"
values:
  beard: false
  hairModel: Marschner
  marschnerGain: 5.0
