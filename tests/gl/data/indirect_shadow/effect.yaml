name: indirect_shadow
description: Test-only - a sphere drawn into a cube's alpha by effects/indirect's shadow pass, blurred, and looked up
include_paths: [../../../../effects/indirect/glsl]
allow_outside: true  # runs the shipped effect's own pass shaders from beside it
output: probe
meshes:
  ball: {generator: sphere, radius: 0.5, segments: [96, 48], translate: [1.2, 0.4, -0.7]}
resources:
  env: {kind: cube, format: rgba16f, size: 96}
  bx: {kind: cube, format: rgba16f, size: 96}
  by: {kind: cube, format: rgba16f, size: 96}
  irr: {kind: cube, format: rgba16f, size: 96}
  probe: {kind: 2d, format: rgba32f, size: [2, 1]}
passes:
  - name: radiance
    fragment: ../indirect_blur/fill.frag
    writes: [env]
    clear: {color: [0, 0, 0, 1]}
  - name: shadow
    vertex: fxlab/mesh.vert
    fragment: ../../../../effects/indirect/shadow.frag
    draw: {meshes: [ball]}
    writes: [env]
    color_mask: [false, false, false, true]
    cube_origin_param: carriedPos
    cube_near: 0.01
  - {name: blur_x, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 0}, reads: {u_source: env}, writes: [bx]}
  - {name: blur_y, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 1}, reads: {u_source: bx}, writes: [by]}
  - {name: irradiance, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 2}, reads: {u_source: by}, writes: [irr]}
  - name: probe
    fragment: shadow_probe.frag
    reads: {u_irradiance: irr}
    writes: [probe]
