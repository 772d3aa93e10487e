// Colour = unit direction from the cube origin; alpha = the face being drawn.
#ifdef LAYERED
in vec3 g_worldPos;  // from layered.geom
#define WORLD g_worldPos
#else
in vec3 v_worldPos;  // from fxlab/mesh.vert
#define WORLD v_worldPos
#endif
out vec4 fragColor;
uniform vec3 u_cameraPosition;  // the cube origin in a cube pass
uniform int u_face;
void main() { fragColor = vec4(normalize(WORLD - u_cameraPosition), float(u_face)); }
