name: suit
description: Hero suit, three metal layers composited in one pass (diffuse + noisy sheen, sharp metal, cube reflection)
camera:
  type: perspective
  fov: 30
  target: [0.6, 0.9, 0.0]
  distance: 3.8
  yaw: 16
  pitch: 5
# The detail given is what a 1920x1080 render needs; `lod_error` lowers it for smaller outputs
# while the meshes stay within half a pixel of it (fxlab.runtime.lod).
meshes:
  hero: {generator: character, height: 1.8, arm_angle: 24, detail: 48, lod_error: 0.5}
  ball: {generator: sphere, radius: 0.4, segments: [64, 48], translate: [0.95, 0.62, -0.2], lod_error: 0.5}
  ring: {generator: torus, major: 0.55, minor: 0.06, segments: [96, 24], translate: [0.95, 0.62, -0.2], rotate: [62, 0, 24], lod_error: 0.5}
resources:
  hdr: {format: rgba16f}             # the suit in linear light: the studio cube is HDR
  depth: {kind: depth, format: depth24}
  # the eight textures of the suit pass: seven maps made by tools/make_suit_textures.py ...
  colorMap: {kind: 2d, file: textures/color.png, wrap: repeat, mipmaps: true}
  specAmountMap: {kind: 2d, format: r8, file: textures/spec_amount.png, wrap: repeat, mipmaps: true}
  specColorMap: {kind: 2d, file: textures/spec_color.png, wrap: repeat, mipmaps: true}
  normalMap: {kind: 2d, file: textures/normal.png, wrap: repeat, mipmaps: true}
  specNoiseMap: {kind: 2d, format: r8, file: textures/spec_noise.png, wrap: repeat, mipmaps: true}
  ratioMap: {kind: 2d, format: r8, file: textures/layer2_ratio.png, wrap: repeat, mipmaps: true}
  reflectMaskMap: {kind: 2d, format: r8, file: textures/reflect_mask.png, wrap: repeat, mipmaps: true}
  # ... and the static environment: an HDR studio cube, also drawn as the background
  env:
    kind: cube
    format: rgba16f
    generator: env_studio
    mipmaps: true
    args:
      size: 128
      top: [0.5, 0.53, 0.6]
      horizon: [0.3, 0.3, 0.33]
      bottom: [0.1, 0.095, 0.09]
      boxes:
        - {direction: [1.0, 0.7, 1.0], size: [40, 28], intensity: 6.0, color: [1.0, 0.96, 0.9]}   # key
        - {direction: [-1.0, 0.3, 0.7], size: [30, 40], intensity: 1.6, color: [0.88, 0.93, 1.0]} # fill
        - {direction: [0.0, 0.16, -1.0], size: [100, 5], intensity: 2.0}                         # strip behind
        - {direction: [-1.0, 0.1, -0.5], size: [7, 70], intensity: 3.0}                          # side strip
        - {direction: [0.0, 1.0, 0.0], size: [40, 40], intensity: 2.0}                            # top
uses:
  tone:
    chain: tonemap                 # chains/tonemap, shared with the focus effect
    group: Tone map
    bind: {hdr: hdr}
    values: {toneOperator: 0}      # a pass-through until a designer turns it on (clamp, exposure 0)
passes:
  - name: background
    fragment: background.frag
    reads: {envMap: env}
    writes: [hdr]
  - name: suit
    vertex: fxlab/mesh.vert
    fragment: suit.frag
    draw: {meshes: [hero, ball, ring]}
    reads:
      colorMap: colorMap
      specAmountMap: specAmountMap
      specColorMap: specColorMap
      normalMap: normalMap
      specNoiseMap: specNoiseMap
      ratioMap: ratioMap
      reflectMaskMap: reflectMaskMap
      envMap: env
    writes: {color: [hdr], depth: depth}
    cull: back
snapshot:
  size: [192, 108]
