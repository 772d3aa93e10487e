# Test effect: one mesh slot for the designer's own mesh files (fxlab.app.mesh_override).
# An orthographic camera looking down -z over [-1, 1]^2, so a mesh's silhouette is the xy
# projection of its triangles; the colour shows the normal, so made-up normals are seen too.
name: meshslot
description: "test: a mesh slot replaced by a file"
camera: {type: orthographic, extent: [-1, 1, -1, 1], distance: 3, yaw: 0, pitch: 0, near: 0.5, far: 6}
meshes:
  model: {generator: sphere, segments: [24, 12], radius: 0.25}
resources:
  output: {format: rgba8}
passes:
  - name: main
    vertex: fxlab/mesh.vert
    fragment: normal.frag
    draw: {mesh: model}
    writes: [output]
    clear: {color: [0, 0, 0, 1]}
    cull: none
