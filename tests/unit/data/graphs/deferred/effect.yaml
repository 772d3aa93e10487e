# A deferred-style chain: gbuffer -> lighting -> tonemap -> output, plus a debug view that
# nothing reads (culled unless kept).
name: deferred
description: graph compiler fixture
camera: {fov: 50, distance: 4}
meshes:
  ball: {generator: sphere, segments: [32, 16], radius: 1.0}
resources:
  albedo: {format: rgba8}
  normal: {format: rgba16f}
  gdepth: {kind: depth, format: depth24}
  lit:    {format: rgba16f}
  debug:  {format: rgba8, size: 0.5}
passes:
  - name: gbuffer
    vertex: gbuffer.vert
    fragment: gbuffer.frag
    draw: {mesh: ball}
    writes: {color: [albedo, normal], depth: gdepth}
    cull: back
  - name: lighting
    fragment: lighting.frag
    reads: {u_albedo: albedo, u_normal: normal, u_depth: gdepth}
    writes: [lit]
  - name: debug
    fragment: debug.frag
    reads: {u_normal: normal}
    writes: [debug]
  - name: tonemap
    fragment: tonemap.frag
    reads: {u_lit: lit}
    writes: [output]
