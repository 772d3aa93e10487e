name: lookdev
description: Ray-traced shader ball with Blinn-Phong, wrap lighting and a tuned Fresnel rim (single pass)
camera:
  type: perspective
  fov: 35
  distance: 8.0
  yaw: 25
  pitch: 12
passes:
  - name: main
    fragment: lookdev.frag
    writes: [output]
