effect: hair
version: 1
description: "Luna mid-motion: neck turned and tilted, cheeks puffed; the hair follows the skinned scalp"
values:
  beard: false
  neckYaw: 35.0
  neckPitch: -10.0
  neckRoll: 12.0
  cheekPuff: 0.8
  smile: 0.5
