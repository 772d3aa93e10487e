# Test graph: a 3d target filled one slice per pass (u_layer), then averaged through a sampler3D.
name: volume
description: "test: a 3d render target"
resources:
  vol: {kind: 3d, format: rgba16f, size: [8, 6, 4], filter: nearest}
passes:
  - {name: slice0, fragment: slice.frag, writes: [vol], layer: 0}
  - {name: slice1, fragment: slice.frag, writes: [vol], layer: 1}
  - {name: slice2, fragment: slice.frag, writes: [vol], layer: 2}
  - {name: slice3, fragment: slice.frag, writes: [vol], layer: 3}
  - {name: show, fragment: show.frag, reads: {u_vol: vol}}
