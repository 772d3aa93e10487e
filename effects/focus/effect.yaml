name: focus
description: A row of mannequins from near to far through the two-layer hybrid depth of field (chains/dof)
camera:
  type: perspective
  fov: 30
  near: 0.1
  far: 60
  target: [0.0, 0.9, -5.0]
  distance: 9.0
  yaw: 12
  pitch: 10
meshes:
  floor: {generator: plane, size: [20, 44], translate: [0, 0, -10]}
  m1: {generator: character, height: 1.8, arm_angle: 20, detail: 24, translate: [1.9, 0, -0.2], rotate: [0, 25, 0]}
  m2: {generator: character, height: 1.8, arm_angle: 30, detail: 24, translate: [-0.5, 0, -1.6], rotate: [0, 10, 0]}
  m3: {generator: character, height: 1.8, arm_angle: 12, detail: 24, translate: [1.1, 0, -4.8], rotate: [0, -5, 0]}
  m4: {generator: character, height: 1.8, arm_angle: 26, detail: 24, translate: [-1.3, 0, -8.5], rotate: [0, -15, 0]}
  m5: {generator: character, height: 1.8, arm_angle: 18, detail: 24, translate: [0.5, 0, -14.0], rotate: [0, -25, 0]}
resources:
  sharp: {format: rgba16f}
  sharpDepth: {kind: depth}
  lit: {format: rgba16f}          # the depth-of-field result, linear HDR
uses:
  dof:
    chain: dof                     # chains/dof: far layer, far blur, near layer, near blur
    group: Depth of field
    bind: {scene: scene}           # the chain re-renders this pass as its far and near layers
    output: lit                    # and hands the result to the tone map
  tone:
    chain: tonemap                 # chains/tonemap: exposure and a filmic curve
    group: Tone map
    bind: {hdr: lit}
passes:
  # The scene as one sharp pass: what the chain re-renders (kept for `--pass scene` and the benchmark).
  - name: scene
    vertex: fxlab/mesh.vert
    fragment: scene.frag
    draw: {meshes: [floor, m1, m2, m3, m4, m5]}
    writes: {color: [sharp], depth: sharpDepth}
    clear: {color: [0.34, 0.4, 0.5, 1.0], depth: 1.0}
    cull: back
snapshot:
  size: [192, 108]
