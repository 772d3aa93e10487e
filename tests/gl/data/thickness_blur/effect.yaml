# Test graph (TECHNIQUES §1, method B): thickness of two overlapping spheres accumulated with
# additive blending into fp16, an 11-tap blur in two separable passes, and a composite.
name: thickness_blur
description: "test: fp16 additive thickness, separable blur, composite"
camera: {type: orthographic, extent: [-2, 2, -2, 2], distance: 3, yaw: 0, pitch: 0, near: 0.5, far: 6}
meshes:
  big:   {generator: sphere, segments: [64, 48], radius: 1.0, translate: [-0.6, 0.0, 0.0]}
  small: {generator: sphere, segments: [64, 48], radius: 0.7, translate: [0.7, 0.2, 0.1]}
resources:
  thick:  {format: r16f}
  blur_x: {format: r32f, filter: nearest}
  blur_y: {format: r32f}
  output: {format: rgba32f}
passes:
  - name: thickness
    vertex: fxlab/mesh.vert
    fragment: thickness.frag
    draw: {meshes: [big, small]}
    writes: [thick]
    blend: add
    cull: none
  - name: blur_h
    fragment: blur.frag
    defines: {AXIS: 0}
    reads: {u_src: thick}
    writes: [blur_x]
  - name: blur_v
    fragment: blur.frag
    defines: {AXIS: 1}
    reads: {u_src: blur_x}
    writes: [blur_y]
  - name: composite
    fragment: composite.frag
    reads: {u_blur: blur_y, u_thick: thick}
    writes: [output]
