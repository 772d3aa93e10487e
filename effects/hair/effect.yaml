name: hair
description: "Styled hair and stubble on a morphing, skinned head (Luna's hairline, Mad Mod Mike's beard)"

# The head is morphed (blend shapes) and then skinned (neck and jaw bones) on the GPU, one texel
# per vertex; guide hairs, stored in the surface space of their roots, are rebuilt on that
# surface every frame, interpolated hairs follow their guide per scalp cell as the scalp maps
# say (density, clump, cut, length, colour), and camera-facing ribbons draw them with
# Kajiya-Kay shading. docs/hair.md describes the passes, the style format and the maps.
defines: {RIG_WIDTH: 256}   # vertices per row of the rig and skin textures (fxlab.scene.head.RIG_WIDTH)

camera:
  type: perspective
  fov: 30
  distance: 5.0
  yaw: 28
  pitch: 6
  target: [0, -0.1, 0]

meshes:
  head:        {generator: head, detail: [48, 40]}
  lunaRibbons: {generator: hair_ribbons, strands: 8192, segments: 16, enabled_by: "!beard"}
  mikeRibbons: {generator: hair_ribbons, strands: 4096, segments: 16, enabled_by: beard}

resources:
  rig:          {generator: head_rig, format: rgba32f, filter: nearest, args: {detail: [48, 40]}}
  # 49 x 41 = 2009 vertices at 256 per row: 8 rows (change with the head's detail)
  skinPos:      {format: rgba32f, size: [256, 8], filter: nearest}
  skinNrm:      {format: rgba32f, size: [256, 8], filter: nearest}
  skinTan:      {format: rgba32f, size: [256, 8], filter: nearest}
  lunaStrands:  {generator: hair_strands, format: rgba32f, filter: nearest,
                 args: {style: styles/luna.hair, segments: 16, strands: 8192, region: [0, 1, 0.5, 1], cell: 2}}
  mikeStrands:  {generator: hair_strands, format: rgba32f, filter: nearest,
                 args: {style: styles/mike.hair, segments: 16, strands: 4096, region: [0.25, 0.75, 0.075, 0.35], cell: 2}}
  lunaPoints:   {format: rgba32f, size: [17, 8192], filter: nearest}
  mikePoints:   {format: rgba32f, size: [17, 4096], filter: nearest}
  lunaDensity:  {file: maps/luna_density.png, format: r8, filter: nearest}
  lunaClump:    {file: maps/luna_clump.png, format: r8}
  lunaCut:      {file: maps/luna_cut.png, format: r8, filter: nearest}
  lunaLength:   {file: maps/luna_length.png, format: r8}
  lunaColour:   {file: maps/luna_colour.png}
  mikeDensity:  {file: maps/mike_density.png, format: r8, filter: nearest}
  mikeClump:    {file: maps/mike_clump.png, format: r8}
  mikeCut:      {file: maps/mike_cut.png, format: r8, filter: nearest}
  mikeLength:   {file: maps/mike_length.png, format: r8}
  mikeColour:   {file: maps/mike_colour.png}
  # 4x MSAA: the hair passes turn each ribbon's coverage alpha into samples (alpha to coverage);
  # readers and the saved image get the resolved texture
  output:       {samples: 4}
  depth:        {kind: depth, samples: 4}
  mTable:       {generator: marschner_m, format: rgba32f, args: {size: 256, alpha_r: -7.5, beta_r: 7.5}}
  nTable:       {generator: marschner_n, format: rgba32f, args: {size: 64, eta: 1.55, absorption: 0.3}}
  # opacity shadow map: 16 slices, four per target (common/osm.glsl)
  osm0:         {format: rgba32f, size: 256}
  osm1:         {format: rgba32f, size: 256}
  osm2:         {format: rgba32f, size: 256}
  osm3:         {format: rgba32f, size: 256}

passes:
  - name: deform
    fragment: deform.frag
    reads: {rig: rig}
    writes: [skinPos, skinNrm, skinTan]
  - name: strands_luna
    fragment: strands.frag
    reads: {strandData: lunaStrands, skinPos: skinPos, skinNrm: skinNrm, skinTan: skinTan,
            densityMap: lunaDensity, clumpMap: lunaClump, cutMap: lunaCut, lengthMap: lunaLength}
    writes: [lunaPoints]
    enabled_by: "!beard"
  - name: strands_mike
    fragment: strands.frag
    reads: {strandData: mikeStrands, skinPos: skinPos, skinNrm: skinNrm, skinTan: skinTan,
            densityMap: mikeDensity, clumpMap: mikeClump, cutMap: mikeCut, lengthMap: mikeLength}
    writes: [mikePoints]
    enabled_by: beard
  - name: shadow_luna
    vertex: ribbon.vert
    fragment: opacity.frag
    defines: {LIGHT_VIEW: 1}
    draw: {mesh: lunaRibbons}
    reads: {strands: lunaPoints, strandData: lunaStrands, colourMap: lunaColour}
    writes: [osm0, osm1, osm2, osm3]
    clear: {color: [0, 0, 0, 0]}
    blend: add
    enabled_by: "!beard"
  - name: shadow_mike
    vertex: ribbon.vert
    fragment: opacity.frag
    defines: {LIGHT_VIEW: 1}
    draw: {mesh: mikeRibbons}
    reads: {strands: mikePoints, strandData: mikeStrands, colourMap: mikeColour}
    writes: [osm0, osm1, osm2, osm3]
    clear: {color: [0, 0, 0, 0]}
    blend: add
    enabled_by: beard
  - name: head
    vertex: head.vert
    fragment: head.frag
    draw: {mesh: head}
    reads: {skinPos: skinPos, skinNrm: skinNrm, lunaColour: lunaColour, lunaDensity: lunaDensity,
            mikeColour: mikeColour, mikeDensity: mikeDensity, osm0: osm0, osm1: osm1, osm2: osm2, osm3: osm3}
    writes: {color: [output], depth: depth}
    clear: {color: [0.11, 0.12, 0.14, 1.0], depth: 1.0}
    cull: back
  - name: hair_luna
    vertex: ribbon.vert
    fragment: ribbon.frag
    draw: {mesh: lunaRibbons}
    reads: {strands: lunaPoints, strandData: lunaStrands, colourMap: lunaColour,
            osm0: osm0, osm1: osm1, osm2: osm2, osm3: osm3, mTable: mTable, nTable: nTable}
    writes: {color: [output], depth: depth}
    alpha_to_coverage: true        # the fragment's alpha is the strand's pixel coverage
    color_mask: [true, true, true, false]   # the picture stays opaque: alpha only picks samples
    enabled_by: "!beard"
  - name: hair_mike
    vertex: ribbon.vert
    fragment: ribbon.frag
    draw: {mesh: mikeRibbons}
    reads: {strands: mikePoints, strandData: mikeStrands, colourMap: mikeColour,
            osm0: osm0, osm1: osm1, osm2: osm2, osm3: osm3, mTable: mTable, nTable: nTable}
    writes: {color: [output], depth: depth}
    alpha_to_coverage: true        # the fragment's alpha is the strand's pixel coverage
    color_mask: [true, true, true, false]   # the picture stays opaque: alpha only picks samples
    enabled_by: beard

# The strand counts under the passes' timing line in the workbench: each hair's row in the points
# target has alpha 1 (shown), 0 (hidden, still computed) or -1 (an unused row).
readouts:
  "Luna strands shown":       {count: lunaPoints, column: 0, channel: a, above: 0.5, enabled_by: "!beard"}
  "Luna strands computed":    {count: lunaPoints, column: 0, channel: a, above: -0.5, enabled_by: "!beard"}
  "Luna segments per strand": {mesh: lunaRibbons, arg: segments, enabled_by: "!beard"}
  "Mike strands shown":       {count: mikePoints, column: 0, channel: a, above: 0.5, enabled_by: beard}
  "Mike strands computed":    {count: mikePoints, column: 0, channel: a, above: -0.5, enabled_by: beard}
  "Mike segments per strand": {mesh: mikeRibbons, arg: segments, enabled_by: beard}

snapshot: {size: [256, 256]}
