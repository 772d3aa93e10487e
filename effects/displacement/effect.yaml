name: displacement
description: Per-pixel displacement through 3D distance maps (16 steps), beside parallax, normal mapping and a brute-force march
camera:
  type: perspective
  fov: 40
  target: [0, 0, 0]
  distance: 2.4
  yaw: 0
  pitch: 0
meshes:
  # A 6x6 plane stood up to face the camera; panel.vert tilts it back by viewAngle.
  panel: {generator: plane, size: [6, 6], rotate: [90, 0, 0]}
  # With showWall: a second 6x6 plane along the panel's top edge, at right angles to it, so a
  # floor (viewAngle near 90) meets a wall rising at its far edge; it tilts with the panel.
  wall: {generator: plane, size: [6, 6], rotate: [180, 0, 0], translate: [0, 3, 3], enabled_by: showWall}
resources:
  depth: {kind: depth, format: depth24}
  # The three height fields, layer 0-2 = bricks, rivets, rock. Distance volumes 256x256x16 each,
  # built from the fields on first use and cached in .fxlab-cache/, stacked along the depth.
  distFields:
    kind: 3d
    format: r8
    generator: distmap
    wrap: repeat
    args:
      depth: 16
      height:
        - {generator: bricks, args: {size: 256}}
        - {generator: rivets, args: {size: 256}}
        - {generator: rock, args: {size: 256}}
  # Normal maps (rgb) with the height in alpha, and colour maps, from the same fields.
  normalFields:
    kind: 2d_array
    generator: stack
    wrap: repeat
    mipmaps: true
    args:
      layers:
        - {generator: normal_from_height, args: {height: {generator: bricks, args: {size: 256}}, depth: 0.06}}
        - {generator: normal_from_height, args: {height: {generator: rivets, args: {size: 256}}, depth: 0.06}}
        - {generator: normal_from_height, args: {height: {generator: rock, args: {size: 256}}, depth: 0.06}}
  colorFields:
    kind: 2d_array
    generator: stack
    wrap: repeat
    mipmaps: true
    args:
      layers:
        - {generator: bricks, args: {size: 256, output: color}}
        - {generator: rivets, args: {size: 256, output: color}}
        - {generator: rock, args: {size: 256, output: color}}
passes:
  - name: surface
    vertex: panel.vert
    fragment: displacement.frag
    draw: {meshes: [panel, wall]}
    reads: {distFields: distFields, normalFields: normalFields, colorFields: colorFields}
    writes: {color: [output], depth: depth}
    clear: {color: [0.09, 0.09, 0.1, 1.0], depth: 1.0}
snapshot:
  size: [256, 256]
