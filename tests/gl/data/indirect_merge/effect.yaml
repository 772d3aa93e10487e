name: indirect_merge
description: Test-only - the room's radiance cube reduced to 24x24 as in effects/indirect, blurred with merged tap pairs and with one fetch per tap
include_paths: [../../../../effects/indirect/glsl]
allow_outside: true  # runs the shipped effect's own pass shaders from beside it
meshes:
  room: {generator: room, size: [5, 3, 5]}
  shelf: {generator: shelf, width: 1.2, height: 1.8, depth: 0.35, translate: [-1.2, 0, -2.3]}
  table: {generator: table, size: [1.2, 0.75, 0.7], translate: [1.5, 0, -1.1]}
  toolbox: {generator: toolbox, size: [0.75, 0.55, 0.4], translate: [0.62, 0, -0.22], rotate: [0, 80, 0]}
resources:
  diffuseTex: {kind: 2d, format: r8, generator: noise, args: {size: 128, frequency: 6}, wrap: repeat, mipmaps: true}
  env: {kind: cube, format: rgba16f, size: 96}
  envDepth: {kind: depth_cube, size: 96}
  small: {kind: cube, format: rgba32f, size: 24}
  mx: {kind: cube, format: rgba32f, size: 24}
  my: {kind: cube, format: rgba32f, size: 24}
  mz: {kind: cube, format: rgba32f, size: 24}
  px: {kind: cube, format: rgba32f, size: 24}
  py: {kind: cube, format: rgba32f, size: 24}
  pz: {kind: cube, format: rgba32f, size: 24}
  output: {kind: 2d, format: rgba32f, size: [4, 2]}  # a glance at mz; the test reads the cubes
passes:
  - name: radiance
    vertex: fxlab/mesh.vert
    fragment: ../../../../effects/indirect/radiance.frag
    draw: {meshes: [shelf, table, toolbox, room]}   # furniture first, as effects/indirect
    reads: {diffuseMap: diffuseTex}
    writes: {color: [env], depth: envDepth}
    clear: {color: [0, 0, 0, 1], depth: 1.0}
    cull: back
    cube_origin_param: cubeCentre
    cube_near: 0.02
  - {name: downsample, fragment: ../../../../effects/indirect/downsample.frag, reads: {u_source: env}, writes: [small]}
  - {name: merged_x, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 0, MERGE_TAPS: 1}, reads: {u_source: small}, writes: [mx]}
  - {name: merged_y, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 1, MERGE_TAPS: 1}, reads: {u_source: mx}, writes: [my]}
  - {name: merged_z, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 2, MERGE_TAPS: 1}, reads: {u_source: my}, writes: [mz]}
  - {name: per_tap_x, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 0}, reads: {u_source: small}, writes: [px]}
  - {name: per_tap_y, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 1}, reads: {u_source: px}, writes: [py]}
  - {name: per_tap_z, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 2}, reads: {u_source: py}, writes: [pz]}
  - {name: view, fragment: ../indirect_blur/latlong.frag, reads: {u_cube: mz}, writes: [output]}
