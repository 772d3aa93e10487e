effect: hair
version: 1
description: "Mad Mod Mike's beard: short guides on the jaw, bare mouth (cut map), mid-smile with the jaw open"
values:
  beard: true
  jawOpen: 0.7
  smile: 0.6
  jawAngle: 14.0
  neckYaw: 22.0
  skinColor: [0.78, 0.55, 0.42]
  hairWidth: 0.005
  hairShine: 40.0
