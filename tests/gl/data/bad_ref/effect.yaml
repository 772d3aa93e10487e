# Broken on purpose: a read of a resource that does not exist and a write of a misspelt one.
name: bad_ref
description: "test: bad references fxlab check must report"
resources:
  blurred: {format: rgba16f}
passes:
  - name: blur
    fragment: copy.frag
    reads: {u_src: sharp}
    writes: [blured]
  - name: show
    fragment: copy.frag
    reads: {u_src: blurred}
    writes: [output]
