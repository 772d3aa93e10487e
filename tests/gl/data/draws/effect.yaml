# Test graph: what passes can draw.
#   gbuffer: a rotated, non-uniformly scaled sphere (an ellipsoid) into two float colour targets
#            and a float depth target (MRT); normals go through u_normalMatrix.
#   card:    a plane moved by its mesh transform; its covered rectangle is known.
#   atlas_*: six passes, each writing one viewport of a 3x2 atlas.
#   cull_*:  a sphere counted front (1) and back (10) faces with additive blending, per cull mode.
name: draws
description: "test: meshes, transforms, MRT, viewports, culling"
camera: {type: orthographic, extent: [-2, 2, -2, 2], distance: 3, yaw: 0, pitch: 0, near: 0.5, far: 6}
meshes:
  egg:  {generator: sphere, segments: [96, 64], radius: 1.0, rotate: [0, 30, 20], scale: [1.6, 0.9, 0.7],
         translate: [0.1, -0.1, 0]}
  card: {generator: plane, size: [1, 1], rotate: [90, 0, 0], scale: [1.0, 1.0, 0.5], translate: [-1.0, 1.0, 0.5]}
  ball: {generator: sphere, segments: [32, 16], radius: 0.75}
resources:
  normals:    {format: rgba32f}
  world:      {format: rgba32f}
  depth:      {kind: depth, format: depth32f}
  cardmask:   {format: r32f}
  atlas:      {format: r32f, size: [48, 32], filter: nearest}
  cull_none:  {format: r32f, size: 0.5}
  cull_back:  {format: r32f, size: 0.5}
  cull_front: {format: r32f, size: 0.5}
  output:     {format: rgba8}
passes:
  - name: gbuffer
    vertex: fxlab/mesh.vert
    fragment: gbuffer.frag
    draw: {mesh: egg}
    writes: {color: [normals, world], depth: depth}
    cull: back
  - name: card
    vertex: fxlab/mesh.vert
    fragment: value.frag
    defines: {VALUE: 1.0}
    draw: {mesh: card}
    writes: [cardmask]
  - {name: atlas_0, fragment: value.frag, defines: {VALUE: 1.0}, writes: [atlas], viewport: [0, 0, 16, 16]}
  - {name: atlas_1, fragment: value.frag, defines: {VALUE: 2.0}, writes: [atlas], viewport: [16, 0, 16, 16]}
  - {name: atlas_2, fragment: value.frag, defines: {VALUE: 3.0}, writes: [atlas], viewport: [32, 0, 16, 16]}
  - {name: atlas_3, fragment: value.frag, defines: {VALUE: 4.0}, writes: [atlas], viewport: [0, 16, 16, 16]}
  - {name: atlas_4, fragment: value.frag, defines: {VALUE: 5.0}, writes: [atlas], viewport: [16, 16, 16, 16]}
  - {name: atlas_5, fragment: value.frag, defines: {VALUE: 6.0}, writes: [atlas], viewport: [32, 16, 16, 16]}
  - {name: cull_n, vertex: fxlab/mesh.vert, fragment: facing.frag, draw: {mesh: ball}, writes: [cull_none],
     blend: add, cull: none}
  - {name: cull_b, vertex: fxlab/mesh.vert, fragment: facing.frag, draw: {mesh: ball}, writes: [cull_back],
     blend: add, cull: back}
  - {name: cull_f, vertex: fxlab/mesh.vert, fragment: facing.frag, draw: {mesh: ball}, writes: [cull_front],
     blend: add, cull: front}
  - name: show
    fragment: show.frag
    reads: {u_normals: normals, u_card: cardmask, u_atlas: atlas, u_none: cull_none, u_back: cull_back,
            u_front: cull_front}
    writes: [output]
