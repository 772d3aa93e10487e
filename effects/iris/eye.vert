// The eyeball mesh: a 50x50 UV sphere [talk] slightly larger than the unit sphere the fragment
// shader traces, so every pixel of the traced ball is covered (its facets lie inside radius 1/cos).
// The mesh turns with the gaze (its pole is the gaze axis). The gaze basis and the spot's matrix
// and cone depend on uniforms only: built here, once per vertex, and handed on flat, where a
// software rasterizer would build them per pixel.
//
// EYE_PART 1 (sclera) presses the cap above the split (plus a margin) onto the circle at its
// latitude, EYE_PART 2 (iris) the rest below it: each pass rasterizes only its part of the ball
// (the fragment shader discards the margin by the traced point), so no pixel runs both the iris'
// refraction and the sclera's veins. Vertices keep their longitude (from u), so the pressed
// triangles degenerate. EYE_PART 0 draws the whole ball in one pass.
#include "glsl/gaze.glsl"
#include "glsl/lights.glsl"

#ifndef EYE_PART
#define EYE_PART 0
#endif
#ifndef ENV_LOD
#define ENV_LOD 0
#endif

in vec3 a_position;
in vec2 a_uv;
uniform mat4 u_model;
uniform mat4 u_viewProjection;
uniform vec3 u_cameraPosition;
#if ENV_LOD
uniform mat4 u_projection;
uniform vec2 u_resolution;
uniform samplerCube envMap;
out float v_envLod;
#endif

out vec3 v_worldPos;
flat out mat3 v_toWorld;
flat out mat4 v_spotVP;
flat out vec4 v_spotAxisOuter;
flat out float v_spotInner;

vec3 pressed(vec3 pos, float latitude) {
    float r = length(pos);
    float phi = 6.28318531 * a_uv.x;  // the lathe's longitude: x = cos, z = -sin
    float ring = sqrt(max(1.0 - latitude * latitude, 0.0));
    return r * vec3(ring * cos(phi), latitude, -ring * sin(phi));
}

// How far past a cut at `latitude` (in dot(p, gaze)) a part's mesh reaches, at this vertex's
// longitude. A pixel's traced hit p lies behind the mesh point it covers: the mesh sits 0.002 to
// 0.004 outside the unit ball, so p is off by up to 0.004 tan(view angle) along the surface, and
// the pressed ring's chords sag 0.001 in dot(p, gaze). The margin is 1.5 times that, at most 0.03
// (near the silhouette): every pixel of a part lies inside its mesh, and the pixels both parts
// rasterize (each shades them in full, one discards) stay a thin ring.
float partMargin(float latitude, mat3 toWorld) {
    vec3 at = (u_model * vec4(toWorld * pressed(a_position, latitude), 1.0)).xyz;
    float c = dot(normalize(at), normalize(u_cameraPosition - at));
    float tanView = c > 0.05 ? sqrt(1.0 - c * c) / c : 20.0;
    return min(0.002 + 0.006 * tanView, 0.03);
}

#if ENV_LOD
// The mip level the reflection's cube lookup needs at a point of the ball, per vertex, for the
// fragments' textureLod: a texture() lookup works it out per pixel from the screen derivatives of
// its direction, which a software rasterizer pays for at every pixel. A pixel spans `pixel` world
// units at the point; on the unit ball the normal turns by that over cos(view angle) (foreshortened),
// the reflected direction by twice it, and a cube face of `size` texels spans 2 in its coordinate,
// which the direction's major axis divides: texels per pixel = size pixel / (cos major).
float envLod(vec3 world) {
    vec3 n = normalize(world);
    vec3 toCam = u_cameraPosition - world;
    float dist = length(toCam);
    vec3 v = toCam / dist;
    float pixel = 2.0 * dist / (u_projection[1][1] * u_resolution.y);
    vec3 r = reflect(-v, n);
    float major = max(max(abs(r.x), abs(r.y)), abs(r.z));
    float texels = float(textureSize(envMap, 0).x) * pixel / (max(dot(n, v), 0.05) * major);
    return log2(max(texels, 1e-6));
}
#endif

void main() {
    vec3 pos = a_position;
    v_toWorld = gazeBasis();
#if EYE_PART == 1
    float cut = partSplit() + partMargin(partSplit(), v_toWorld);
    if (pos.y > cut * length(pos)) pos = pressed(pos, cut);
#elif EYE_PART == 2
    float cut = partSplit() - partMargin(partSplit(), v_toWorld);
    if (pos.y < cut * length(pos)) pos = pressed(pos, cut);
#endif
    vec4 world = u_model * vec4(v_toWorld * pos, 1.0);
    v_worldPos = world.xyz;
    v_spotVP = spotViewProjection();
    v_spotAxisOuter = spotAxisOuter();
    v_spotInner = spotInner();
    gl_Position = u_viewProjection * world;
#if ENV_LOD
    v_envLod = envLod(world.xyz);
#endif
}
