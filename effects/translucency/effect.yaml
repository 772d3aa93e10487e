name: translucency
description: "Translucent skin from measured thickness (Luna): a hand against a bright light, coloured by a thickness ramp, with bones and veins"

# A hand stands between the camera and a bright light. The thickness along each view ray is
# measured (method A: farthest back face minus nearest front face into fp16; method B: all
# faces, front subtracted and back added, into fp32), the bones inside get their own channel,
# both are blurred 11x11 in two separable passes, and the blurred thickness picks the colour of
# the transmitted light from a ramp. docs/translucency.md describes the passes.
camera:
  type: perspective
  fov: 30
  distance: 5.2
  yaw: 0
  pitch: 3
  target: [0, 0.05, 0]

meshes:
  # The hand and its skeleton share their arguments so the bones lie inside the flesh.
  hand:  {generator: hand, length: 2.0, spread: 9, curl: 6, detail: 24, rotate: [0, -14, 0], enabled_by: "!oracleSphere"}
  bones: {generator: hand_bones, length: 2.0, spread: 9, curl: 6, detail: 12, rotate: [0, -14, 0], enabled_by: "!oracleSphere"}
  # The oracle scene: a unit sphere, whose thickness seen along z is 2 sqrt(1 - r^2).
  ball:  {generator: sphere, segments: [50, 50], radius: 1.0, enabled_by: oracleSphere}

# The thickness is measured and blurred at half the output resolution: the blur keeps nothing
# finer, and the fetches of the blur and the layer passes fall to a quarter. The blur's taps are
# half a texel apart (blurStep 0.5), one output pixel, so its kernel keeps its size on screen.
resources:
  frontLayer: {format: r16f, filter: nearest, size: 0.5}   # method A: nearest front face
  backLayer:  {format: r16f, filter: nearest, size: 0.5}   # method A: farthest back face
  layerDepth: {kind: depth, size: 0.5}
  layerSums:  {format: rg32f, filter: nearest, size: 0.5}  # method B: R body, G bones (always all layers)
  thick:      {format: rg32f, size: 0.5}                   # the thickness map: R body, G bones, world units
  blurX:      {format: rg32f, size: 0.5}
  blurred:    {format: rg32f, size: 0.5}
  shaded:     {format: rgba16f, filter: nearest}  # linear colour; alpha = distance from the eye
  sceneDepth: {kind: depth}
  rampSkin:   {generator: ramp, format: rgba16f, args: {thin: [1.0, 0.75, 0.55], thick: [0.45, 0.03, 0.02]}}
  rampWax:    {generator: ramp, format: rgba16f, args: {thin: [1.0, 0.95, 0.80], thick: [0.80, 0.36, 0.06],
                                                        stops: [[0.5, [0.98, 0.74, 0.40]]]}}
  rampJade:   {generator: ramp, format: rgba16f, args: {thin: [0.82, 0.98, 0.80], thick: [0.02, 0.26, 0.10],
                                                        stops: [[0.45, [0.30, 0.74, 0.42]]]}}
  veins:      {generator: veins, format: r16f, wrap: repeat, mipmaps: true,
               args: {size: [256, 256], frequency: 3, width: 0.09, seed: 7}}

passes:
  # -- thickness, method A (allLayers off) ------------------------------------------------
  - name: front_a
    vertex: mesh.vert
    fragment: layer.frag
    draw: {meshes: [hand, ball]}
    writes: {color: [frontLayer], depth: layerDepth}
    cull: back
    enabled_by: "!allLayers"
  - name: back_a
    vertex: mesh.vert
    fragment: layer.frag
    draw: {meshes: [hand, ball]}
    writes: {color: [backLayer], depth: layerDepth}
    clear: {color: [0, 0, 0, 0], depth: 0.0}
    depth: {func: greater}
    cull: front
    enabled_by: "!allLayers"
  # -- thickness, method B (allLayers on) -------------------------------------------------
  - name: layers_b
    vertex: mesh.vert
    fragment: layer.frag
    defines: {SIGNED: 1}
    draw: {meshes: [hand, ball]}
    writes: [layerSums]
    blend: add
    enabled_by: allLayers
  # -- internal occluders: the skeleton, all layers, into G ---------------------------------
  - name: bones
    vertex: mesh.vert
    fragment: layer.frag
    defines: {SIGNED: 1, CHANNEL: 1}
    draw: {meshes: [bones]}
    writes: [layerSums]
    blend: add
  # -- the unblurred thickness map (R body, G bones), either method ------------------------
  - name: thickness
    fragment: thickness.frag
    reads: {frontLayer: frontLayer, backLayer: backLayer, layerSums: layerSums}
    writes: [thick]
  # -- 11x11 blur as two separable passes ------------------------------------------------
  - name: blur_x
    vertex: blur.vert
    fragment: blur.frag
    defines: {BLUR_AXIS: "vec2(1.0, 0.0)"}
    reads: {source: thick}
    writes: [blurX]
  - name: blur_y
    vertex: blur.vert
    fragment: blur.frag
    defines: {BLUR_AXIS: "vec2(0.0, 1.0)"}
    reads: {source: blurX}
    writes: [blurred]
  # -- ramp, veins, influence, mix, bright diffuse ---------------------------------------
  - name: shade
    vertex: mesh.vert
    fragment: shade.frag
    draw: {meshes: [hand, ball]}
    reads: {blurredThickness: blurred, rampSkin: rampSkin, rampWax: rampWax, rampJade: rampJade, veinMap: veins}
    writes: {color: [shaded], depth: sceneDepth}
    cull: back
  # -- the light behind, the surface over it, tone curve ---------------------------------
  - name: composite
    vertex: composite.vert
    fragment: composite.frag
    reads: {shaded: shaded, thicknessMap: thick, blurred: blurred}
    writes: [output]
