# Test graph: persistent resources carry the previous frame.
#   step reads last frame's `state` (declared before state's writer) and adds 1 into `next`;
#   store copies `next` back into `state`; `twice` ping-pongs a persistent accumulator twice a frame.
name: persistent
description: "test: frame counters in persistent resources"
resources:
  state:  {format: r32f, size: [4, 4], persistent: true, clear: [5, 0, 0, 0]}
  next:   {format: r32f, size: [4, 4]}
  acc:    {format: rg32f, size: [4, 4], persistent: true}
  output: {format: rgba32f, size: [4, 4]}
passes:
  - name: step
    fragment: add.frag
    reads: {u_src: state}
    writes: [next]
  - name: store
    fragment: copy.frag
    reads: {u_src: next}
    writes: [state]
  - name: twice
    fragment: add.frag
    repeat: 2
    reads: {u_src: acc}
    writes: [acc]
  - name: show
    fragment: show.frag
    reads: {u_next: next, u_acc: acc}
    writes: [output]
