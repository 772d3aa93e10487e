name: indirect
description: Indirect light from a blurred 96x96 radiance cube with a soft omnidirectional shadow in its alpha (Mad Mod Mike)
include_paths: [glsl]
camera:
  fov: 50
  target: [0.2, 0.9, 0]
  distance: 3.1
  yaw: 40
  pitch: 8
  near: 0.05
  far: 40

# materials.glsl numbers the meshes [room, shelf, table, toolbox]; the radiance and room passes
# draw them furniture first, [shelf, table, toolbox, room] (radiance.frag and room.vert map the
# index), so that the walls hidden behind the furniture fail the depth test before they are shaded.
meshes:
  room: {generator: room, size: [5, 3, 5]}
  shelf: {generator: shelf, width: 1.2, height: 1.8, depth: 0.35, translate: [-1.2, 0, -2.3]}
  table: {generator: table, size: [1.2, 0.75, 0.7], translate: [1.5, 0, -1.1]}
  toolbox: {generator: toolbox, size: [0.75, 0.55, 0.4], translate: [0.62, 0, -0.22], rotate: [0, 80, 0]}
  character: {generator: character, height: 1.8, detail: 20}
  # The same figure, coarser, for its shadow in the cube: its chords depart from the curves by
  # 1.2 cm at most (about a texel of the 96x96 cube at the carried light's distance), and the
  # shadow is box-reduced and blurred by 30 degrees after it. A third of the triangles (2544 of
  # 7280), drawn six times.
  shadowCaster: {generator: character, height: 1.8, detail: 12}
  lamp: {generator: sphere, radius: 1, segments: [12, 8]}

resources:
  diffuseTex: {kind: 2d, format: r8, generator: noise, args: {size: 128, frequency: 6}, wrap: repeat, mipmaps: true}
  env: {kind: cube, format: rgba16f, size: 96}          # unblurred radiance (rgb) + soft shadow mask (a)
  envDepth: {kind: depth_cube, size: 96}
  # The blurs run on a 24x24 reduction of env: their 30-degree kernels keep nothing finer, and
  # at 3.75 degrees a texel their 3-degree taps are neighbours, so they merge in pairs.
  envSmall: {kind: cube, format: rgba16f, size: 24}     # env, 4x4 box-averaged
  blurX: {kind: cube, format: rgba16f, size: 24}
  blurY: {kind: cube, format: rgba16f, size: 24}
  irradiance: {kind: cube, format: rgba16f, size: 24}   # blurred around X, Y and Z
  depth: {kind: depth, size: 1.0}

passes:
  # 1. the room without the character, from the cube centre, simplified shader [talk]
  - name: radiance
    vertex: fxlab/mesh.vert
    fragment: radiance.frag
    draw: {meshes: [shelf, table, toolbox, room]}
    reads: {diffuseMap: diffuseTex}
    writes: {color: [env], depth: envDepth}
    clear: {color: [0, 0, 0, 1], depth: 1.0}
    cull: back
    cube_origin_param: cubeCentre
    cube_near: 0.02
  # 2. the character seen from the carried light writes alpha 0 (no depth) [talk]
  - name: shadow
    vertex: fxlab/mesh.vert
    fragment: shadow.frag
    draw: {meshes: [shadowCaster]}
    writes: [env]
    color_mask: [false, false, false, true]
    cube_origin_param: carriedPos
    cube_near: 0.01
  # 3. the cube reduced to 24x24, then three cylindrical blurs over all six faces (RGB and the
  #    shadow alpha alike)
  - name: downsample
    fragment: downsample.frag
    reads: {u_source: env}
    writes: [envSmall]
  - name: blur_x
    fragment: blur.frag
    defines: {AXIS: 0, MERGE_TAPS: 1}
    reads: {u_source: envSmall}
    writes: [blurX]
  - name: blur_y
    fragment: blur.frag
    defines: {AXIS: 1, MERGE_TAPS: 1}
    reads: {u_source: blurX}
    writes: [blurY]
  - name: irradiance
    fragment: blur.frag
    defines: {AXIS: 2, MERGE_TAPS: 1}
    reads: {u_source: blurY}
    writes: [irradiance]
  # 4. the camera view: room with the soft shadow, the character with indirect light, lamps
  - name: room
    vertex: room.vert
    fragment: room.frag
    draw: {meshes: [shelf, table, toolbox, room]}
    reads: {diffuseMap: diffuseTex, u_irradiance: irradiance}
    writes: {color: [output], depth: depth}
    clear: {color: [0, 0, 0, 1], depth: 1.0}
    cull: back
  - name: character
    vertex: fxlab/mesh.vert
    fragment: character.frag
    draw: {meshes: [character]}
    reads: {u_irradiance: irradiance}
    writes: {color: [output], depth: depth}
    cull: back
  - name: lamps
    vertex: lamp.vert
    fragment: lamp.frag
    draw: {meshes: [lamp], instances: 3}   # one per light: lamp.vert places instance i at light i
    writes: {color: [output], depth: depth}
