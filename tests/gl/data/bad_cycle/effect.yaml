# Broken on purpose: glow reads halo, halo reads glow (neither is persistent): a cycle.
name: bad_cycle
description: "test: a cycle fxlab check must report"
resources:
  glow: {format: rgba16f}
  halo: {format: rgba16f}
passes:
  - name: glow_pass
    fragment: copy.frag
    reads: {u_src: halo}
    writes: [glow]
  - name: halo_pass
    fragment: copy.frag
    reads: {u_src: glow}
    writes: [halo]
  - name: show
    fragment: copy.frag
    reads: {u_src: halo}
    writes: [output]
