name: omnishadow_oracle
description: Test-only - effects/omnishadow's shadow maps around scenes with known answers, probed by random and conical queries
include_paths: [../../../../effects/omnishadow/glsl, ../../../../effects/indirect/glsl]
allow_outside: true  # runs the shipped effect's own pass shaders from beside it
output: qShadow
# The light sits at (0.3, 1.2, -0.2) in these tests (pass lightPos); walls and balls are placed around it.
meshes:
  walls: {generator: box, size: 2.4, inward: true, translate: [0.3, 1.2, -0.2], enabled_by: showWalls}
  ball: {generator: sphere, radius: 0.3, segments: [160, 80], translate: [1.7, 1.48, 0.08], enabled_by: showBall}
  ball2: {generator: sphere, radius: 0.25, segments: [160, 80], translate: [1.1, 2.0, 0.4], enabled_by: showBall}
  room: {generator: room, size: [5, 3, 5], enabled_by: showRoom}
  shelf: {generator: shelf, width: 1.2, height: 1.8, depth: 0.35, translate: [-1.2, 0, -2.3], enabled_by: showRoom}
  table: {generator: table, size: [1.2, 0.75, 0.7], translate: [1.5, 0, -1.1], enabled_by: showRoom}
  toolbox: {generator: toolbox, size: [0.75, 0.55, 0.4], translate: [0.62, 0, -0.22], rotate: [0, 80, 0], enabled_by: showRoom}
  character: {generator: character, height: 1.8, detail: 20, enabled_by: showRoom}
resources:
  atlas: {kind: depth, size: [3072, 2048], filter: nearest}
  ind32: {kind: cube, format: rg32f, size: 64}
  ind16: {kind: cube, format: rg16f, size: 64}
  lightCube: {kind: depth_cube, size: 1024, compare: less_equal, filter: nearest}
  qDir: {kind: 2d, format: rgba32f, size: [128, 128]}
  qUV: {kind: 2d, format: rgba32f, size: [128, 128]}
  qExact: {kind: 2d, format: rgba32f, size: [128, 128]}
  qShadow: {kind: 2d, format: rgba32f, size: [128, 128]}
passes:
  - {name: atlas_px, vertex: ../../../../effects/omnishadow/atlas_face.vert, fragment: ../../../../effects/omnishadow/depth.frag, defines: {FACE: 0},
     draw: {meshes: [walls, ball, ball2, room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [0, 0, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: atlas_nx, vertex: ../../../../effects/omnishadow/atlas_face.vert, fragment: ../../../../effects/omnishadow/depth.frag, defines: {FACE: 1},
     draw: {meshes: [walls, ball, ball2, room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [1024, 0, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: atlas_py, vertex: ../../../../effects/omnishadow/atlas_face.vert, fragment: ../../../../effects/omnishadow/depth.frag, defines: {FACE: 2},
     draw: {meshes: [walls, ball, ball2, room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [2048, 0, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: atlas_ny, vertex: ../../../../effects/omnishadow/atlas_face.vert, fragment: ../../../../effects/omnishadow/depth.frag, defines: {FACE: 3},
     draw: {meshes: [walls, ball, ball2, room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [0, 1024, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: atlas_pz, vertex: ../../../../effects/omnishadow/atlas_face.vert, fragment: ../../../../effects/omnishadow/depth.frag, defines: {FACE: 4},
     draw: {meshes: [walls, ball, ball2, room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [1024, 1024, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: atlas_nz, vertex: ../../../../effects/omnishadow/atlas_face.vert, fragment: ../../../../effects/omnishadow/depth.frag, defines: {FACE: 5},
     draw: {meshes: [walls, ball, ball2, room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [2048, 1024, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: indirection, fragment: ../../../../effects/omnishadow/indirection.frag, writes: [ind32, ind16]}
  - name: real_cube
    vertex: fxlab/mesh.vert
    fragment: ../../../../effects/omnishadow/depth.frag
    draw: {meshes: [walls, ball, ball2, room, shelf, table, toolbox, character]}
    writes: {depth: lightCube}
    cube_origin_param: lightPos
    cube_near: 0.05
    cube_far: 20
    polygon_offset_params: [offsetFactor, offsetUnits]
  - name: query
    fragment: query.frag
    reads: {u_atlas: atlas, u_ind16: ind16, u_ind32: ind32, u_cube: lightCube}
    writes: [qDir, qUV, qExact, qShadow]
    seamless_param: querySeamless
