name: indirect_blur
description: Test-only - a constant or linear field on a float cube through effects/indirect's three cylindrical blurs, one fetch per tap (blur_*, irradiance) and with merged tap pairs (merged_*)
include_paths: [../../../../effects/indirect/glsl]
allow_outside: true  # runs the shipped effect's own pass shaders from beside it
resources:
  src: {kind: cube, format: rgba32f, size: 96}
  bx: {kind: cube, format: rgba32f, size: 96}
  by: {kind: cube, format: rgba32f, size: 96}
  bz: {kind: cube, format: rgba32f, size: 96}
  mx: {kind: cube, format: rgba32f, size: 96}
  my: {kind: cube, format: rgba32f, size: 96}
  mz: {kind: cube, format: rgba32f, size: 96}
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
  - {name: merged_x, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 0, MERGE_TAPS: 1}, reads: {u_source: src}, writes: [mx]}
  - {name: merged_y, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 1, MERGE_TAPS: 1}, reads: {u_source: mx}, writes: [my]}
  - {name: merged_z, fragment: ../../../../effects/indirect/blur.frag, defines: {AXIS: 2, MERGE_TAPS: 1}, reads: {u_source: my}, writes: [mz]}
  - name: view
    fragment: latlong.frag
    reads: {u_cube: bz}
    writes: [output]
