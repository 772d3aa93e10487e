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
resources:
  depth: {kind: depth, format: depth24}
  # Distance volumes W x H x D built from the height fields on first use, cached in .fxlab-cache/.
  distBricks: {kind: 3d, format: r8, generator: distmap, wrap: repeat,
               args: {height: {generator: bricks, args: {size: 256}}, depth: 16}}
  distRivets: {kind: 3d, format: r8, generator: distmap, wrap: repeat,
               args: {height: {generator: rivets, args: {size: 256}}, depth: 16}}
  distRock: {kind: 3d, format: r8, generator: distmap, wrap: repeat,
             args: {height: {generator: rock, args: {size: 256}}, depth: 16}}
  # Normal maps (rgb) with the height in alpha, and colour maps, from the same fields.
  normalBricks: {kind: 2d, generator: normal_from_height, wrap: repeat, mipmaps: true,
                 args: {height: {generator: bricks, args: {size: 256}}, depth: 0.06}}
  normalRivets: {kind: 2d, generator: normal_from_height, wrap: repeat, mipmaps: true,
                 args: {height: {generator: rivets, args: {size: 256}}, depth: 0.06}}
  normalRock: {kind: 2d, generator: normal_from_height, wrap: repeat, mipmaps: true,
               args: {height: {generator: rock, args: {size: 256}}, depth: 0.06}}
  colorBricks: {kind: 2d, generator: bricks, wrap: repeat, mipmaps: true, args: {size: 256, output: color}}
  colorRivets: {kind: 2d, generator: rivets, wrap: repeat, mipmaps: true, args: {size: 256, output: color}}
  colorRock: {kind: 2d, generator: rock, wrap: repeat, mipmaps: true, args: {size: 256, output: color}}
passes:
  - name: surface
    vertex: panel.vert
    fragment: displacement.frag
    draw: {mesh: panel}
    reads:
      distBricks: distBricks
      distRivets: distRivets
      distRock: distRock
      normalBricks: normalBricks
      normalRivets: normalRivets
      normalRock: normalRock
      colorBricks: colorBricks
      colorRivets: colorRivets
      colorRock: colorRock
    writes: {color: [output], depth: depth}
    clear: {color: [0.09, 0.09, 0.1, 1.0], depth: 1.0}
snapshot:
  size: [256, 256]
