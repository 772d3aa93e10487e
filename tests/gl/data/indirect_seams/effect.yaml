name: indirect_seams
description: Test-only - the room's radiance cube blurred by effects/indirect's blur and by a plain per-face blur, probed across the twelve edges
include_paths: [../../../../effects/indirect/glsl]
allow_outside: true  # runs the shipped effect's own pass shaders from beside it
output: probeReal
meshes:
  room: {generator: room, size: [5, 3, 5]}
  shelf: {generator: shelf, width: 1.2, height: 1.8, depth: 0.35, translate: [-1.2, 0, -2.3]}
  table: {generator: table, size: [1.2, 0.75, 0.7], translate: [1.5, 0, -1.1]}
  toolbox: {generator: toolbox, size: [0.75, 0.55, 0.4], translate: [0.62, 0, -0.22], rotate: [0, 80, 0]}
resources:
  diffuseTex: {kind: 2d, format: r8, generator: noise, args: {size: 128, frequency: 6}, wrap: repeat, mipmaps: true}
  env: {kind: cube, format: rgba16f, size: 96}
  envDepth: {kind: depth_cube, size: 96}
  bx: {kind: cube, format: rgba16f, size: 96}
  by: {kind: cube, format: rgba16f, size: 96}
  irr: {kind: cube, format: rgba16f, size: 96}
  px: {kind: cube, format: rgba16f, size: 96}
  py: {kind: cube, format: rgba16f, size: 96}
  pz: {kind: cube, format: rgba16f, size: 96}
  probeReal: {kind: 2d, format: rgba32f, size: [48, 192]}
  probeFace: {kind: 2d, format: rgba32f, size: [48, 192]}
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
  - {name: blur_x, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 0}, reads: {u_source: env}, writes: [bx]}
  - {name: blur_y, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 1}, reads: {u_source: bx}, writes: [by]}
  - {name: irradiance, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 2}, reads: {u_source: by}, writes: [irr]}
  - {name: perface_s, fragment: perface_blur.frag, defines: {AXIS: 0}, reads: {u_source: env}, writes: [px]}
  - {name: perface_t, fragment: perface_blur.frag, defines: {AXIS: 1}, reads: {u_source: px}, writes: [py]}
  - {name: perface, fragment: perface_blur.frag, defines: {AXIS: 0}, reads: {u_source: py}, writes: [pz]}
  - {name: probe, fragment: seam_probe.frag, reads: {u_cube: irr}, writes: [probeReal]}
  - {name: probe_perface, fragment: seam_probe.frag, reads: {u_cube: pz}, writes: [probeFace]}
