name: indirect_blur
description: Test-only - a constant or linear field on a float cube through effects/indirect's three cylindrical blurs
include_paths: [../../../../effects/indirect/glsl]
allow_outside: true  # runs the shipped effect's own pass shaders from beside it
resources:
  src: {kind: cube, format: rgba32f, size: 96}
  bx: {kind: cube, format: rgba32f, size: 96}
  by: {kind: cube, format: rgba32f, size: 96}
  bz: {kind: cube, format: rgba32f, size: 96}
  output: {kind: 2d, format: rgba32f, size: [64, 32]}
passes:
  - name: fill
    fragment: fill.frag
    writes: [src]
  - name: blur_x
    fragment: ../../../../effects/indirect/blur.frag
    defines: {AXIS: 0}
    reads: {u_source: src}
    writes: [bx]
  - name: blur_y
    fragment: ../../../../effects/indirect/blur.frag
    defines: {AXIS: 1}
    reads: {u_source: bx}
    writes: [by]
  - name: irradiance
    fragment: ../../../../effects/indirect/blur.frag
    defines: {AXIS: 2}
    reads: {u_source: by}
    writes: [bz]
  - name: view
    fragment: latlong.frag
    reads: {u_cube: bz}
    writes: [output]
