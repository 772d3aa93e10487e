// Depth-only shadow faces: the rasteriser writes the depth, the shader nothing. The polygon
// offset below is applied by the graph (polygon_offset_params) to every face of both maps.
uniform float offsetFactor = 2.0;  // @range(0, 8) @group("Shadow") @label("Polygon offset factor") @tip("Depth slope scale")
uniform float offsetUnits = 4.0;   // @range(0, 64) @group("Shadow") @label("Polygon offset units") @tip("In depth-buffer steps")
void main() {}
