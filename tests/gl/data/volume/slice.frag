// Texel (x, y) of slice z holds (x, y, z, 1) in texel units.
out vec4 fragColor;
uniform int u_layer;
void main() { fragColor = vec4(floor(gl_FragCoord.xy), float(u_layer), 1.0); }
