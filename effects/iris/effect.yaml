name: iris
description: "Ray-traced eye (Luna): refraction through the cornea onto an iris sphere, limbus blend (single pass)"
camera:
  type: perspective
  fov: 30
  distance: 4.6
  yaw: 0
  pitch: 0
passes:
  - name: eye
    fragment: eye.frag
