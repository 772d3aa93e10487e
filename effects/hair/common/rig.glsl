// Reading the rig texture and the deformed surface (fxlab.scene.head documents the layout).
// RIG_WIDTH vertices per row; the rig has RIG_BLOCKS blocks of equal height.
#define RIG_BLOCKS 12

ivec2 vertexTexel(int vid) { return ivec2(vid % RIG_WIDTH, vid / RIG_WIDTH); }

vec4 rigFetch(sampler2D rig, int block, int vid) {
    int rows = textureSize(rig, 0).y / RIG_BLOCKS;
    ivec2 t = vertexTexel(vid);
    return texelFetch(rig, ivec2(t.x, block * rows + t.y), 0);
}

// The frame at a point of the deformed surface given by triangle vertices and barycentrics:
// columns T, B, N (fxlab.scene.head.surface_frames computes the same on the CPU).
void surfaceFrame(sampler2D pos, sampler2D nrm, sampler2D tan, ivec3 v, vec3 b,
                  out vec3 root, out mat3 tbn) {
    root = b.x * texelFetch(pos, vertexTexel(v.x), 0).xyz + b.y * texelFetch(pos, vertexTexel(v.y), 0).xyz
         + b.z * texelFetch(pos, vertexTexel(v.z), 0).xyz;
    vec3 n = normalize(b.x * texelFetch(nrm, vertexTexel(v.x), 0).xyz + b.y * texelFetch(nrm, vertexTexel(v.y), 0).xyz
                     + b.z * texelFetch(nrm, vertexTexel(v.z), 0).xyz);
    vec4 t0 = texelFetch(tan, vertexTexel(v.x), 0);
    vec3 t = b.x * t0.xyz + b.y * texelFetch(tan, vertexTexel(v.y), 0).xyz + b.z * texelFetch(tan, vertexTexel(v.z), 0).xyz;
    t = normalize(t - n * dot(t, n));
    tbn = mat3(t, cross(n, t) * t0.w, n);
}
