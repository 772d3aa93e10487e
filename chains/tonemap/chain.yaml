name: tonemap
description: Exposure, a filmic curve (ACES fit) and display gamma, from a linear HDR image to the output
inputs:
  hdr: {kind: 2d}        # a linear colour resource of the host
passes:
  - name: tonemap
    fragment: tonemap.frag
    reads: {u_hdr: hdr}
    writes: [output]     # the chain's output: the host's output unless `output:` says otherwise
