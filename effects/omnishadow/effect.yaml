name: omnishadow
description: Hard omnidirectional shadows of two point lights from virtual cube maps (depth atlas + indirection cube) against real depth cubes, in the indirect room
include_paths: [glsl, ../indirect/glsl, ../indirect]  # the room shares the indirect effect's shaders and meshes
camera:
  fov: 50
  target: [0.2, 0.9, 0]
  distance: 3.1
  yaw: 40
  pitch: 8
  near: 0.05
  far: 40

# The indirect room's scene. The order [room, shelf, table, toolbox, character] matters:
# materials.glsl picks colours by u_meshIndex, and scene.frag gives index 4 the character colour.
meshes:
  room: {generator: room, size: [5, 3, 5]}
  shelf: {generator: shelf, width: 1.2, height: 1.8, depth: 0.35, translate: [-1.2, 0, -2.3]}
  table: {generator: table, size: [1.2, 0.75, 0.7], translate: [1.5, 0, -1.1]}
  toolbox: {generator: toolbox, size: [0.75, 0.55, 0.4], translate: [0.62, 0, -0.22], rotate: [0, 80, 0]}
  character: {generator: character, height: 1.8, detail: 20}
  lamp: {generator: sphere, radius: 1, segments: [12, 8]}

resources:
  diffuseTex: {kind: 2d, format: r8, generator: noise, args: {size: 128, frequency: 6}, wrap: repeat, mipmaps: true}
  atlas: {kind: depth, size: [3072, 2048], filter: nearest}            # the virtual cube: six 1024² faces, raw depth
  ind32: {kind: cube, format: rg32f, size: 64}                          # indirection cube, direction -> atlas (u, v)
  ind16: {kind: cube, format: rg16f, size: 64}                          # the same in 16 bits [talk]
  lightCube: {kind: depth_cube, size: 1024, compare: less_equal, filter: nearest}        # the real depth cube (samplerCubeShadow)
  fillAtlas: {kind: depth, size: [3072, 2048], filter: nearest}                         # the same two for the fill light
  fillCube: {kind: depth_cube, size: 1024, compare: less_equal, filter: nearest}
  softMask: {kind: cube, format: rgba16f, size: 96}                     # character seen from the light: alpha 0
  softX: {kind: cube, format: rgba16f, size: 96}
  softY: {kind: cube, format: rgba16f, size: 96}
  softBlur: {kind: cube, format: rgba16f, size: 96}
  depth: {kind: depth, size: 1.0}

passes:
  # 1. the virtual cube: six depth-only faces along +X -X +Y -Y +Z -Z into one atlas, FOV a little over 90°
  - {name: atlas_px, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 0},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [0, 0, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: atlas_nx, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 1},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [1024, 0, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: atlas_py, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 2},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [2048, 0, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: atlas_ny, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 3},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [0, 1024, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: atlas_pz, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 4},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [1024, 1024, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: atlas_nz, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 5},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: atlas}, viewport: [2048, 1024, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  # 2. the indirection cube, RG32F and RG16F in one pass
  - name: indirection
    fragment: indirection.frag
    writes: [ind32, ind16]
  # 3. the real depth cube, the same casters from the same light
  - name: real_cube
    vertex: fxlab/mesh.vert
    fragment: depth.frag
    draw: {meshes: [room, shelf, table, toolbox, character]}
    writes: {depth: lightCube}
    cube_origin_param: lightPos
    cube_near: 0.05
    cube_far: 20
    polygon_offset_params: [offsetFactor, offsetUnits]
  # 3b. the fill light: its own atlas and depth cube (the indirection cube serves every light)
  - {name: fill_px, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 0, FILL_LIGHT: 1},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: fillAtlas}, viewport: [0, 0, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: fill_nx, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 1, FILL_LIGHT: 1},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: fillAtlas}, viewport: [1024, 0, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: fill_py, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 2, FILL_LIGHT: 1},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: fillAtlas}, viewport: [2048, 0, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: fill_ny, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 3, FILL_LIGHT: 1},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: fillAtlas}, viewport: [0, 1024, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: fill_pz, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 4, FILL_LIGHT: 1},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: fillAtlas}, viewport: [1024, 1024, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - {name: fill_nz, vertex: atlas_face.vert, fragment: depth.frag, defines: {FACE: 5, FILL_LIGHT: 1},
     draw: {meshes: [room, shelf, table, toolbox, character]}, writes: {depth: fillAtlas}, viewport: [2048, 1024, 1024, 1024],
     polygon_offset_params: [offsetFactor, offsetUnits]}
  - name: fill_cube
    vertex: fxlab/mesh.vert
    fragment: depth.frag
    draw: {meshes: [room, shelf, table, toolbox, character]}
    writes: {depth: fillCube}
    cube_origin_param: fillPos
    cube_near: 0.05
    cube_far: 20
    polygon_offset_params: [offsetFactor, offsetUnits]
  # 4. the soft shadow [talk]: the character from the light into a cube's alpha, blurred around X, Y, Z
  - name: soft
    vertex: fxlab/mesh.vert
    fragment: ../indirect/shadow.frag
    draw: {meshes: [character]}
    writes: [softMask]
    clear: {color: [1, 1, 1, 1]}
    cube_origin_param: lightPos
    cube_near: 0.01
  - {name: soft_x, fragment: ../indirect/blur.frag, defines: {AXIS: 0}, reads: {u_source: softMask}, writes: [softX]}
  - {name: soft_y, fragment: ../indirect/blur.frag, defines: {AXIS: 1}, reads: {u_source: softX}, writes: [softY]}
  - {name: soft_z, fragment: ../indirect/blur.frag, defines: {AXIS: 2}, reads: {u_source: softY}, writes: [softBlur]}
  # 5. the camera view; seamless cube filtering follows seamlessLookup (off: the indirection needs it off)
  - name: scene
    vertex: fxlab/mesh.vert
    fragment: scene.frag
    draw: {meshes: [room, shelf, table, toolbox, character]}
    reads: {diffuseMap: diffuseTex, u_atlas: atlas, u_ind16: ind16, u_ind32: ind32, u_cube: lightCube, u_soft: softBlur,
            u_fillAtlas: fillAtlas, u_fillCube: fillCube}
    writes: {color: [output], depth: depth}
    clear: {color: [0, 0, 0, 1], depth: 1.0}
    cull: back
    seamless_param: seamlessLookup
  - name: lamp
    vertex: lamp.vert
    fragment: lamp.frag
    draw: {meshes: [lamp]}
    writes: {color: [output], depth: depth}
  - name: lamp_fill
    vertex: lamp.vert
    fragment: lamp.frag
    defines: {FILL_LIGHT: 1}
    draw: {meshes: [lamp]}
    writes: {color: [output], depth: depth}
  # 6. debug views of the atlas and the indirection cube over the image (mapView)
  - name: maps
    fragment: debug.frag
    reads: {u_atlas: atlas, u_ind32: ind32}
    writes: [output]
    seamless: false

# Goldens at 4:3, large enough for one-texel lines at face borders (the pitfall preset) to show.
snapshot:
  size: [192, 144]
