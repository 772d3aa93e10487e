name: indirect_probe
description: Test-only - a direction-coloured box in a cube from a movable origin, looked up through effects/indirect's lookup
include_paths: [../../../../effects/indirect/glsl]
output: lookups
meshes:
  box: {generator: box, size: 4, inward: true}
  first: {generator: box, size: [0.8, 1.6, 0.1], translate: [-0.5, 0, 0]}
  second: {generator: box, size: [0.8, 1.6, 0.1], translate: [0.5, 0, 0]}
resources:
  cube: {kind: cube, format: rgba32f, size: 96}
  lookups: {kind: 2d, format: rgba32f, size: [64, 64]}
  near: {kind: 2d, format: rgba32f, size: [64, 64]}
  far: {kind: 2d, format: rgba32f, size: [64, 64]}
  bentDir: {kind: 2d, format: rgba32f, size: [64, 64]}
  bent: {kind: 2d, format: rgba32f, size: [64, 64]}
  meshIds: {kind: 2d, format: rgba32f, size: [32, 16]}
camera: {type: orthographic, extent: [-1, 1, -1, 1], target: [0, 0, 0], distance: 3, yaw: 0, pitch: 0}
passes:
  - name: radiance
    vertex: fxlab/mesh.vert
    fragment: direction.frag
    draw: {meshes: [box]}
    writes: [cube]
    cube_origin_param: probeOrigin
  - name: lookup
    fragment: lookup.frag
    reads: {u_cube: cube}
    writes: [lookups, near, far, bentDir, bent]
  - name: mesh_ids
    vertex: fxlab/mesh.vert
    fragment: mesh_index.frag
    draw: {meshes: [first, second]}
    writes: [meshIds]
    clear: {color: [-1, -1, -1, -1]}
