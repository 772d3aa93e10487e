name: lod_check
description: Test-only - the suit's meshes and camera, drawn as given and at their level of detail, as normals and coverage
camera: {type: perspective, fov: 30, target: [0.6, 0.9, 0.0], distance: 3.8, yaw: 16, pitch: 5}
meshes:
  hero: {generator: character, height: 1.8, arm_angle: 24, detail: 48}
  ball: {generator: sphere, radius: 0.4, segments: [64, 48], translate: [0.95, 0.62, -0.2]}
  ring: {generator: torus, major: 0.55, minor: 0.06, segments: [96, 24], translate: [0.95, 0.62, -0.2], rotate: [62, 0, 24]}
  hero_lod: {generator: character, height: 1.8, arm_angle: 24, detail: 48, lod_error: 0.5}
  ball_lod: {generator: sphere, radius: 0.4, segments: [64, 48], translate: [0.95, 0.62, -0.2], lod_error: 0.5}
  ring_lod: {generator: torus, major: 0.55, minor: 0.06, segments: [96, 24], translate: [0.95, 0.62, -0.2], rotate: [62, 0, 24], lod_error: 0.5}
resources:
  full: {format: rgba32f}
  fullDepth: {kind: depth}
  lod: {format: rgba32f}
  lodDepth: {kind: depth}
  output: {format: rgba32f}
passes:
  - name: full
    vertex: fxlab/mesh.vert
    fragment: normal.frag
    draw: {meshes: [hero, ball, ring]}
    writes: {color: [full], depth: fullDepth}
    clear: {color: [0, 0, 0, 0], depth: 1.0}
    cull: back
  - name: lod
    vertex: fxlab/mesh.vert
    fragment: normal.frag
    draw: {meshes: [hero_lod, ball_lod, ring_lod]}
    writes: {color: [lod], depth: lodDepth}
    clear: {color: [0, 0, 0, 0], depth: 1.0}
    cull: back
  - name: view
    fragment: view.frag
    reads: {u_full: full, u_lod: lod}
    writes: [output]
