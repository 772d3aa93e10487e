effect: translucency
version: 1
description: "Debug: the unblurred thickness map (R of pass thickness) as grey: black 0, white 0.3 world units or more"
values:
  debugView: "Thickness (raw)"
  allLayers: false
  thicknessMin: 0.0
  thicknessMax: 0.3
