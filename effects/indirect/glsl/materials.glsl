// Diffuse colours of the room and its furniture, numbered [room, shelf, table, toolbox]: meshColor's
// index. A pass drawing them in another order maps its u_meshIndex (indirect's radiance.frag and room.vert).
#ifndef INDIRECT_MATERIALS_GLSL
#define INDIRECT_MATERIALS_GLSL

uniform sampler2D diffuseMap;  // @hidden the "main diffuse texture" (bound by the graph): tileable noise
uniform float textureAmount = 0.35;  // @range(0, 1) @group("Room") @tip("How much the diffuse texture darkens")
uniform float textureTiles = 3.0;    // @range(1, 16) @group("Room") @tip("Texture repeats per wall")
uniform vec3 floorColor = vec3(0.30, 0.22, 0.20);    // @color @group("Room")
uniform vec3 ceilingColor = vec3(0.70, 0.70, 0.66);  // @color @group("Room")
uniform vec3 wallLeftColor = vec3(0.14, 0.48, 0.18);  // @color @group("Room") @tip("The -X wall")
uniform vec3 wallRightColor = vec3(0.72, 0.62, 0.46); // @color @group("Room") @tip("The +X wall")
uniform vec3 wallBackColor = vec3(0.22, 0.32, 0.62);  // @color @group("Room") @tip("The -Z wall")
uniform vec3 wallFrontColor = vec3(0.66, 0.60, 0.50); // @color @group("Room") @tip("The +Z wall")
uniform vec3 shelfColor = vec3(0.50, 0.30, 0.14);    // @color @group("Furniture")
uniform vec3 tableColor = vec3(0.85, 0.62, 0.12);    // @color @group("Furniture")
uniform vec3 toolboxColor = vec3(0.85, 0.04, 0.02);  // @color @group("Furniture")

// The room box faces inwards: its normal says which wall a fragment is on.
vec3 roomColor(vec3 N) {
    if (N.y > 0.5) return floorColor;
    if (N.y < -0.5) return ceilingColor;
    if (N.x > 0.5) return wallLeftColor;
    if (N.x < -0.5) return wallRightColor;
    if (N.z > 0.5) return wallBackColor;
    return wallFrontColor;
}

vec3 meshColor(int mesh, vec3 N) {
    if (mesh == 0) return roomColor(N);
    if (mesh == 1) return shelfColor;
    if (mesh == 2) return tableColor;
    return toolboxColor;
}

// Albedo = material colour times the diffuse texture; `bias` is the mip bias (the radiance
// cube uses > 1: it is blurred afterwards, so fine texture detail is wasted work).
#ifndef MATERIAL_COLOURS_ONLY  // a vertex shader may pick colours, but has no biased fetches
vec3 texturedAlbedo(vec3 color, vec2 uv, float bias) {
    float tex = texture(diffuseMap, uv * textureTiles, bias).r;
    return color * mix(1.0, tex, textureAmount);
}

vec3 surfaceAlbedo(int mesh, vec3 N, vec2 uv, float bias) {
    return texturedAlbedo(meshColor(mesh, N), uv, bias);
}
#endif

#endif
