# Test graph (TECHNIQUES §0.1): directions written into cube targets three ways, then sampled back.
#   box_faces: a box around the cube origin drawn into each face, coloured by its direction;
#   face_rays: a fullscreen pass per face, direction from inverse(u_faceProjection * u_faceView);
#   layered:   the box drawn once, a geometry shader routing it to all six faces with gl_Layer.
# probe samples the cubes at many directions (MRT: both lookups and the direction used).
name: cube_dirs
description: "test: cube-face rendering and sampling"
meshes:
  box: {generator: box, size: 2.0}
resources:
  dirs:    {kind: cube, format: rgba32f, size: 96}
  rays:    {kind: cube, format: rgba32f, size: 96}
  layers:  {kind: cube, format: rgba16f, size: 32, filter: nearest}
  looked:  {format: rgba32f, size: [64, 64]}
  used:    {format: rgba32f, size: [64, 64]}
  output:  {format: rgba32f, size: [64, 64]}
passes:
  - name: box_faces
    vertex: fxlab/mesh.vert
    fragment: direction.frag
    draw: {mesh: box}
    writes: [dirs]
    cube_origin: [0, 0, 0]
  - name: face_rays
    fragment: face_rays.frag
    writes: [rays]
    cube_origin: [0.5, -2, 3]
  - name: layered
    vertex: fxlab/mesh.vert
    geometry: layered.geom
    defines: {LAYERED: 1}
    fragment: direction.frag
    draw: {mesh: box}
    writes: [layers]
    cube_origin: [0, 0, 0]
  - name: probe
    fragment: probe.frag
    reads: {u_dirs: dirs, u_rays: rays}
    writes: [output, looked, used]
