// The indirection cube [talk]: each texel holds the atlas (u, v) of its direction, written to an
// RG32F and an RG16F cube at once (the lookup's `indirection` switch picks one). Values are exact
// at texel centres; LINEAR filtering within a face then reproduces the linear map in between.
#include "cube.glsl"
#include "omni.glsl"

layout(location = 0) out vec4 out32;
layout(location = 1) out vec4 out16;
uniform int u_face;
uniform vec2 u_texelSize;

void main() {
    vec2 st = gl_FragCoord.xy * u_texelSize;
    vec2 uv = atlasUV(u_face, st * 2.0 - 1.0, atlasFactor);
    out32 = vec4(uv, 0.0, 1.0);
    out16 = vec4(uv, 0.0, 1.0);
}
