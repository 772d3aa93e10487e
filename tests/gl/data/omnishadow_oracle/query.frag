// Test-only probe of effects/omnishadow's lookups: one query (a vector L from the light) per
// texel, random over the sphere or on cones around a ball, and what each method answers.
#include "lookup.glsl"

layout(location = 0) out vec4 qDir;    // L (xyz)
layout(location = 1) out vec4 qUV;     // atlas uv through the RG32F (xy) and RG16F (zw) indirection cubes
layout(location = 2) out vec4 qExact;  // exact atlas uv (xy), d_ref (z), face (w)
layout(location = 3) out vec4 qShadow; // lit: virtual RG32F, virtual exact, real cube, virtual RG16F

uniform bool showWalls = false;
uniform bool showBall = false;
uniform bool showRoom = false;
uniform bool querySeamless = false;
uniform int queryMode = 0;            // 0 random directions and distances, 1 a cone around coneAxis
uniform float queryNear = 0.1;
uniform float queryFar = 6.0;
uniform vec3 coneAxis = vec3(1.0, 0.0, 0.0);
uniform float coneMax = 0.5;          // radians: the cone's polar angle spans 0..coneMax across x
uniform vec2 u_resolution;

uint hash(uint x) {  // a 32-bit integer mix (lowbias32)
    x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
    return x;
}
float unit(uint x) { return float(hash(x) >> 8) / 16777216.0; }

vec3 queryVector() {
    uvec2 p = uvec2(gl_FragCoord.xy);
    uint i = p.y * uint(u_resolution.x) + p.x;
    if (queryMode == 1) {
        float theta = coneMax * gl_FragCoord.x / u_resolution.x;
        float phi = 6.28318530718 * gl_FragCoord.y / u_resolution.y;
        vec3 a = normalize(coneAxis);
        vec3 t = normalize(cross(a, abs(a.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
        vec3 b = cross(a, t);
        vec3 d = cos(theta) * a + sin(theta) * (cos(phi) * t + sin(phi) * b);
        return d * queryFar;
    }
    float z = 2.0 * unit(3u * i) - 1.0;
    float phi = 6.28318530718 * unit(3u * i + 1u);
    vec3 d = vec3(sqrt(max(1.0 - z * z, 0.0)) * vec2(cos(phi), sin(phi)), z);
    return d * mix(queryNear, queryFar, unit(3u * i + 2u));
}

void main() {
    vec3 L = queryVector();
    float ref = depthRef(L) - shadowBias;
    vec2 uv32 = texture(u_ind32, L).rg;
    vec2 uv16 = texture(u_ind16, L).rg;
    vec2 exact = exactAtlasUV(L, atlasFactor);
    qDir = vec4(L, 1.0);
    qUV = vec4(uv32, uv16);
    qExact = vec4(exact, depthRef(L), float(cubeFace(L)));
    qShadow = vec4(atlasShadow(u_atlas, uv32, ref, pcf), atlasShadow(u_atlas, exact, ref, pcf),
                   cubeShadow(u_cube, L, ref, pcf), atlasShadow(u_atlas, uv16, ref, pcf));
}
