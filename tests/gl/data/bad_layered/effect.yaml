# Broken on purpose, in a way only GL can see: a geometry shader draws all six faces of a cube
# (gl_Layer) but the depth target is a plain 2d texture, so the layered framebuffer is incomplete.
name: bad_layered
description: "test: a framebuffer GL refuses"
resources:
  env: {kind: cube, format: rgba8, size: 16}
  flat: {kind: depth, size: [16, 16]}
passes:
  - {name: faces, geometry: six.geom, fragment: white.frag, writes: {color: [env], depth: flat}}
  - {name: show, fragment: show.frag, reads: {u_env: env}}
