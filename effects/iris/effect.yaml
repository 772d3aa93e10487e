name: iris
description: "Ray-traced eye (Luna): 50x50 sphere mesh traced through the cornea onto an iris sphere, traced 4x4 PCF spot shadows, cube reflections, HDR + tone map, in a face"
include_paths: [glsl]
camera:
  type: perspective
  fov: 30
  distance: 4.6
  yaw: 0
  pitch: 0
  near: 0.5
  far: 20
meshes:
  eyeball: {generator: sphere, segments: [50, 50], radius: 1.004}   # covers the traced unit ball
  face: {generator: plane, size: [5, 5], segments: [96, 96], enabled_by: showFace}
  lashes: {generator: plane, size: [1, 1], segments: [140, 6], enabled_by: showFace}   # both lids' lash cards (lashes.vert)
resources:
  shadowMap: {kind: depth, format: depth24, size: 1024, compare: less_equal, filter: linear}
  depth: {kind: depth, format: depth24}
  hdr: {kind: 2d, format: rgba16f}
  # the iris (procedural or the photograph) and its spot shadow, baked each frame by the iris_pattern pass
  # over the iris plane (the limbus ring's square); the size is IRIS_PATTERN_SIZE in glsl/iris.glsl
  irisPattern: {kind: 2d, format: rgba16f, size: 320}
  # the cornea's spot shadows for the iris part, baked each frame by the shadow_bake pass on an
  # eye-space (x, z) grid (shadow_bake.frag): the 4x4 PCF at the cornea point p and the 2x2 at p;
  # the size is SHADOW_BAKE_SIZE in glsl/shadowbake.glsl
  shadowBake: {kind: 2d, format: rg16f, size: 256}
  veinTex: {kind: 2d, format: r8, generator: veins, args: {size: 256, frequency: 4, width: 0.05, branches: 0.7}, wrap: repeat, mipmaps: true}
  env:
    kind: cube
    format: rgba16f
    generator: env_studio
    mipmaps: true
    args:
      size: 64
      top: [0.30, 0.32, 0.36]
      horizon: [0.16, 0.15, 0.15]
      bottom: [0.05, 0.045, 0.04]
      boxes:
        - {direction: [2.0, 3.2, 4.4], size: [26, 20], intensity: 5.0, color: [1.0, 0.96, 0.9]}   # the spot
        - {direction: [-4.0, 0.8, 3.0], size: [30, 40], intensity: 1.2, color: [0.85, 0.92, 1.0]} # fill
        - {direction: [0.0, 0.3, -1.0], size: [80, 12], intensity: 1.5}                         # behind
passes:
  # 1. spot-light shadow map of the face (the eyeball itself is traced, not rasterised, here)
  - name: shadow
    vertex: shadow.vert
    fragment: shadow.frag
    draw: {meshes: [face]}
    writes: {depth: shadowMap}
    clear: {depth: 1.0}
    cull: none
    polygon_offset: [1.5, 2.0]
  - name: shadow_lashes
    vertex: lashes.vert
    fragment: lashes_shadow.frag
    defines: {SHADOW_PASS: 1}
    draw: {meshes: [lashes]}
    writes: {depth: shadowMap}
    cull: none
    polygon_offset: [1.5, 2.0]
  # the eyeball casts too: the sclera, a little inside the traced ball (its own lit side stays lit),
  # with the cornea cut out so light reaches the iris through it
  - name: shadow_ball
    vertex: shadow.vert
    fragment: shadow.frag
    defines: {EYEBALL: 1}
    draw: {meshes: [eyeball]}
    writes: {depth: shadowMap}
    cull: none
    polygon_offset: [1.5, 2.0]
  # the iris (pattern or photo) and the traced q's 4x4 PCF into the iris texture over the iris plane
  # (320x320: a tenth of the pixels the iris covers full screen), once a frame
  - name: iris_pattern
    fragment: iris_pattern.frag
    reads: {shadowMap: shadowMap}
    writes: [irisPattern]
  # the cornea points' 4x4 PCF, once a frame on a grid (a sixteenth of the pixels the iris covers
  # full screen), instead of once a pixel
  - name: shadow_bake
    fragment: shadow_bake.frag
    reads: {shadowMap: shadowMap}
    writes: [shadowBake]
  # 2. the skin and lids around the eye, first so the eye's hidden fragments fail the depth test; the face and
  #    the eye write HDR and, tone mapped as they draw, the display image (no full-screen pass re-reads hdr)
  - name: face
    vertex: face.vert
    fragment: skin.frag
    draw: {meshes: [face]}
    reads: {shadowMap: shadowMap}
    writes: {color: [hdr, output], depth: depth}
    clear: {color: [0.0, 0.0, 0.0, 1.0], depth: 1.0}  # black: a fixed point of the tone map (both targets)
    cull: none
  # 3. the eye: a 50x50 sphere mesh, ray traced per fragment, in two parts split at the limbus (eye.vert):
  #    the sclera part skips the refraction and the iris, the iris part the veins
  - name: sclera
    vertex: eye.vert
    fragment: eye.frag
    defines: {EYE_PART: 1}
    draw: {meshes: [eyeball]}
    reads: {shadowMap: shadowMap, envMap: env, veinMap: veinTex, irisPatternMap: irisPattern, shadowBakeMap: shadowBake}
    writes: {color: [hdr, output], depth: depth}
    cull: back
  - name: eye
    vertex: eye.vert
    fragment: eye.frag
    defines: {EYE_PART: 2, SHADOW_BAKE: 1, ENV_LOD: 1}
    draw: {meshes: [eyeball]}
    reads: {shadowMap: shadowMap, envMap: env, veinMap: veinTex, irisPatternMap: irisPattern, shadowBakeMap: shadowBake}
    writes: {color: [hdr, output], depth: depth}
    cull: back
  # 4. the lashes, in front of lids and eye
  - name: lashes
    vertex: lashes.vert
    fragment: lashes.frag
    draw: {meshes: [lashes]}
    reads: {shadowMap: shadowMap}
    writes: {color: [hdr, output], depth: depth}
    cull: none
