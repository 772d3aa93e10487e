# Test graph: a chain whose transient targets share pooled textures (a and c, b and d).
# Each pass adds its own constant, so a wrong sharing shows as a wrong sum.
name: pool_chain
description: "test: pooled transient targets"
resources:
  a: {format: r32f, size: 0.5}
  b: {format: r32f, size: 0.5}
  c: {format: r32f, size: 0.5}
  d: {format: r32f, size: 0.5}
  output: {format: rgba32f, size: 0.5}
passes:
  - {name: pa, fragment: first.frag, defines: {K: 1.0}, writes: [a]}
  - {name: pb, fragment: add.frag, defines: {K: 10.0}, reads: {u_src: a}, writes: [b]}
  - {name: pc, fragment: add.frag, defines: {K: 100.0}, reads: {u_src: b}, writes: [c]}
  - {name: pd, fragment: add.frag, defines: {K: 1000.0}, reads: {u_src: c}, writes: [d]}
  - {name: show, fragment: add.frag, defines: {K: 0.0}, reads: {u_src: d}, writes: [output]}
