name: dof
description: Two-layer hybrid depth of field (far layer at 0.71x with a 17-fetch blur, near layer with depth test LESS and a 9-fetch blur)
# A post chain: it runs only inside an effect that lists it under `uses:` (docs/effect-format.md).
inputs:
  scene: {kind: scene}   # the host pass that draws the scene: re-rendered as the far and the near layer
output: result
resources:
  far:        {format: rgba16f, size: 0.71}            # [talk] about half the pixels
  farDepth:   {kind: depth, format: depth24, size: 0.71}
  farBlur:    {format: rgba16f, size: 0.71}
  near:       {format: rgba16f}
  nearDepth:  {kind: depth, format: depth24}           # [talk] 24-bit depth for the near layer
  front:      {format: rgba16f}                        # third layer (option): blurred objects in front
  frontDepth: {kind: depth, format: depth24}
  frontBlur:  {format: rgba16f}
  result:     {format: rgba16f}
passes:
  # 1. far layer: the scene from the split plane to the camera's far plane, at 0.71x
  - name: far
    scene: scene
    camera_near: zSplit
    writes: {color: [far], depth: farDepth}
  # 2. far blur at the same size: 17 fetches, outer weight 0..48 from the far layer's depth
  - name: far_blur
    fragment: far_blur.frag
    reads: {u_far: far, u_farDepth: farDepth}
    writes: [farBlur]
  # 3. near layer: the blurred far colour as a full-screen quad at depth 1.0 ...
  - name: near_far
    fragment: near_far.frag
    reads: {u_farBlur: farBlur}
    writes: {color: [near], depth: nearDepth}
    clear: {depth: 1.0}
    depth: {test: false}          # written unconditionally: gl_FragDepth = 1.0
  # ... then the scene from the camera's near plane to the split, depth test LESS [talk]
  - name: near
    scene: scene
    camera_far: zSplit
    enabled_by: "!threeLayer"
    writes: {color: [near], depth: nearDepth}
    clear: false
    depth: {func: less}
  - name: near_3                  # with the third layer, the near layer starts at frontSplit
    scene: scene
    camera_near: frontSplit
    camera_far: zSplit
    enabled_by: threeLayer
    writes: {color: [near], depth: nearDepth}
    clear: false
    depth: {func: less}
  - name: near_seam               # LESS_EQUAL on top: geometry at the split overwrites far pixels (the seam)
    scene: scene
    camera_far: zSplit
    enabled_by: seamLessEqual
    writes: {color: [near], depth: nearDepth}
    clear: false
    depth: {func: less_equal}
  # third layer [talk, future work]: objects nearer than frontSplit with alpha, blurred with their alpha
  - name: front
    scene: scene
    camera_far: frontSplit
    enabled_by: threeLayer
    writes: {color: [front], depth: frontDepth}
    clear: {color: [0, 0, 0, 0], depth: 1.0}
  - name: front_blur
    fragment: front_blur.frag
    reads: {u_front: front, u_frontDepth: frontDepth}
    enabled_by: threeLayer
    writes: [frontBlur]
  # 4. near blur: 9 fetches, outer weight 0..16; depth == 1.0 pixels (from the far layer) are not blurred again
  - name: near_blur
    fragment: near_blur.frag
    reads: {u_near: near, u_nearDepth: nearDepth, u_frontBlur: frontBlur}
    writes: [result]
