name: lookdev
description: Ray-traced shader ball (Blinn-Phong, wrap lighting, tuned Fresnel rim) on a stage with contact shadows, grey and chrome spheres and a colour chart (single pass)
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
