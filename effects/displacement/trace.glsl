// Ray tracing through a distance volume (Donnelly, GPU Gems 2 ch. 8; TECHNIQUES §2).
// Texture space: (u, v) across the surface, w = 1 at the top of the relief, 0 at the bottom.
// The volume stores min(distance to the surface in voxels / D, 1), so a step of that size
// along a ray whose voxel-space direction has unit length never enters the surface.
// A texture may hold several volumes of depth D stacked along its depth (layer 0 at the
// bottom): one sampler then serves several height fields, and picking one is arithmetic, not
// a branch (software rasterizers run the texture fetches of every branch).
// fxlab/distmap/trace.py is the numpy twin of every function here (the oracle of the tests).
#ifndef DISPLACEMENT_TRACE_GLSL
#define DISPLACEMENT_TRACE_GLSL

// Layer `layer` of `layers` as (scale, bias, lo, hi): the texture depth of local depth w is
// clamp(w * scale + bias, lo, hi). The clamp stops at the layer's outer voxel centres, as
// CLAMP_TO_EDGE does for a single volume: the volume repeats across u and v, never in depth
// (a REPEAT fetch at w = 1 would blend the top layer with the solid bottom), and stacked
// layers never blend into each other. A single volume is layer 0 of 1.
vec4 volumeLayer(sampler3D vol, int layer, int layers) {
    float n = float(layers);
    float half_ = 0.5 / float(textureSize(vol, 0).z);
    float bias = float(layer) / n;
    return vec4(1.0 / n, bias, bias + half_, bias + 1.0 / n - half_);
}

float distanceAt(sampler3D vol, vec3 p, vec4 lay) {
    return textureLod(vol, vec3(p.xy, clamp(p.z * lay.x + lay.y, lay.z, lay.w)), 0.0).r;
}

// The per-step offset: a ray direction given in texture space (u, v per unit, w in depths)
// made unit-length in voxels, then scaled by (D/W, D/H, 1) so that tc += dist * offset.
vec3 traceOffset(sampler3D vol, vec3 dirTex, vec4 lay) {
    vec3 size = vec3(textureSize(vol, 0)) * vec3(1.0, 1.0, lay.x);
    vec3 voxel = normalize(dirTex * size);
    return voxel * vec3(size.z / size.x, size.z / size.y, 1.0);
}

// `iterations` distance steps from `start`; `steps` counts those that still moved the ray by
// more than 0.01 voxel (how many it took to converge).
vec3 traceDistance(sampler3D vol, vec3 start, vec3 offset, int iterations, vec4 lay, out int steps) {
    float eps = 0.01 / (float(textureSize(vol, 0).z) * lay.x);
    vec3 tc = start;
    steps = 0;
    for (int i = 0; i < iterations; ++i) {
        float dist = distanceAt(vol, tc, lay);
        if (dist > eps) steps = i + 1;
        tc += dist * offset;
    }
    return tc;
}

// Reference: `count` equal steps from the top to the bottom of the volume; the first sample
// closer than 0.02 voxel to the surface is refined by bisection (8 halvings).
vec3 traceBrute(sampler3D vol, vec3 start, vec3 offset, int count, vec4 lay) {
    float eps = 0.02 / (float(textureSize(vol, 0).z) * lay.x);
    float tEnd = start.z / max(-offset.z, 1e-6);
    float dt = tEnd / float(count);
    float t0 = 0.0;
    float t1 = tEnd;
    for (int i = 1; i <= count; ++i) {
        float t = dt * float(i);
        if (distanceAt(vol, start + t * offset, lay) <= eps) { t1 = t; break; }
        t0 = t;
    }
    for (int k = 0; k < 8; ++k) {
        float tm = 0.5 * (t0 + t1);
        if (distanceAt(vol, start + tm * offset, lay) <= eps) t1 = tm; else t0 = tm;
    }
    return start + t1 * offset;
}

// Light visibility at a hit: trace from where the ray towards the light leaves the top of the
// volume back down to the hit; landing short of it means something in between casts a shadow.
// `bias` (voxels) keeps a hit that is still a little above the surface from shadowing itself.
float traceShadow(sampler3D vol, vec3 hit, vec3 toLightTex, int iterations, float bias, float softness, vec4 lay) {
    if (toLightTex.z <= 1e-4) return 0.0;
    vec3 offset = traceOffset(vol, -toLightTex, lay);
    vec3 top = hit + toLightTex * ((1.0 - hit.z) / toLightTex.z);
    int steps;
    vec3 land = traceDistance(vol, top, offset, iterations, lay, steps);
    float gap = (land.z - hit.z) * float(textureSize(vol, 0).z) * lay.x;  // in voxels
    return 1.0 - smoothstep(bias, bias + max(softness, 1e-3), gap);
}
#endif
