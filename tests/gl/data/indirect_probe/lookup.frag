// Test-only: 4096 lookups of the cube through effects/indirect's lookup functions.
//   lookups = v (Fibonacci direction of the pixel index), near = cube(v) with C = 0,
//   far = cube(v + 2.7 v) = cube(3.7 v), bentDir = w, bent = cube(v + 1.7 w) with P - centre = w.
#include "indirect.glsl"

layout(location = 0) out vec4 outDir;
layout(location = 1) out vec4 outNear;
layout(location = 2) out vec4 outFar;
layout(location = 3) out vec4 outBentDir;
layout(location = 4) out vec4 outBent;

uniform samplerCube u_cube;

vec3 fibonacci(int i, int n) {
    float y = 1.0 - 2.0 * (float(i) + 0.5) / float(n);
    float r = sqrt(max(0.0, 1.0 - y * y));
    float phi = float(i) * 2.39996322972865332;  // golden angle
    return vec3(r * cos(phi), y, r * sin(phi));
}

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    int i = px.y * 64 + px.x;
    vec3 v = fibonacci(i, 4096);
    vec3 w = 0.5 * fibonacci((i * 7 + 3) % 4096, 4096);
    vec3 centre = vec3(0.4, -0.3, 0.2);  // any point: only P - centre matters
    outDir = vec4(v, 0.0);
    outNear = indirectDiffuse(u_cube, v, centre, centre, 0.0).rgbr;
    outFar = indirectDiffuse(u_cube, v, centre + v, centre, 2.7).rgbr;
    outBentDir = vec4(w, 0.0);
    outBent = indirectDiffuse(u_cube, v, centre + w, centre, 1.7).rgbr;
}
