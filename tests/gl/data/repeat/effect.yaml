# Test graph: `repeat: N` ping-pong. init writes (0, -1, 0, 0); each iteration adds 1 to r,
# stores u_iteration in g and adds it to b, so after N iterations r = N, g = N - 1, b = N(N-1)/2.
name: repeat
description: "test: ping-pong iterations"
resources:
  acc:    {format: rgba32f, size: [8, 8]}
  output: {format: rgba32f, size: [8, 8]}
passes:
  - name: init
    fragment: init.frag
    writes: [acc]
  - name: iterate
    fragment: iterate.frag
    repeat: 7
    reads: {u_acc: acc}
    writes: [acc]
  - name: show
    fragment: show.frag
    reads: {u_acc: acc}
    writes: [output]
