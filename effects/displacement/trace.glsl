// Ray tracing through a distance volume (Donnelly, GPU Gems 2 ch. 8; TECHNIQUES §2).
// Texture space: (u, v) across the surface, w = 1 at the top of the relief, 0 at the bottom.
// The volume stores min(distance to the surface in voxels / D, 1), so a step of that size
// along a ray whose voxel-space direction has unit length never enters the surface.
// fxlab/distmap/trace.py is the numpy twin of every function here (the oracle of the tests).
#ifndef DISPLACEMENT_TRACE_GLSL
#define DISPLACEMENT_TRACE_GLSL

// The volume repeats across u and v, never in depth: clamp w to the outer voxel centres, as
// CLAMP_TO_EDGE would (a REPEAT fetch at w = 1 would blend the top layer with the solid bottom).
float distanceAt(sampler3D vol, vec3 p) {
    float d = float(textureSize(vol, 0).z);
    p.z = clamp(p.z, 0.5 / d, 1.0 - 0.5 / d);
    return textureLod(vol, p, 0.0).r;
}

// The per-step offset: a ray direction given in texture space (u, v per unit, w in depths)
// made unit-length in voxels, then scaled by (D/W, D/H, 1) so that tc += dist * offset.
vec3 traceOffset(sampler3D vol, vec3 dirTex) {
    vec3 size = vec3(textureSize(vol, 0));
    vec3 voxel = normalize(dirTex * size);
    return voxel * vec3(size.z / size.x, size.z / size.y, 1.0);
}

// `iterations` distance steps from `start`; `steps` counts those that still moved the ray by
// more than 0.01 voxel (how many it took to converge).
vec3 traceDistance(sampler3D vol, vec3 start, vec3 offset, int iterations, out int steps) {
    float d = float(textureSize(vol, 0).z);
    float eps = 0.01 / d;
    vec2 zr = vec2(0.5 / d, 1.0 - 0.5 / d);  // distanceAt's clamp, hoisted out of the loop
    vec3 tc = start;
    steps = 0;
    for (int i = 0; i < iterations; ++i) {
        float dist = textureLod(vol, vec3(tc.xy, clamp(tc.z, zr.x, zr.y)), 0.0).r;
        if (dist > eps) steps = i + 1;
        tc += dist * offset;
    }
    return tc;
}

// Reference: `count` equal steps from the top to the bottom of the volume; the first sample
// closer than 0.02 voxel to the surface is refined by bisection (8 halvings).
vec3 traceBrute(sampler3D vol, vec3 start, vec3 offset, int count) {
    float eps = 0.02 / float(textureSize(vol, 0).z);
    float tEnd = start.z / max(-offset.z, 1e-6);
    float dt = tEnd / float(count);
    float t0 = 0.0;
    float t1 = tEnd;
    for (int i = 1; i <= count; ++i) {
        float t = dt * float(i);
        if (distanceAt(vol, start + t * offset) <= eps) { t1 = t; break; }
        t0 = t;
    }
    for (int k = 0; k < 8; ++k) {
        float tm = 0.5 * (t0 + t1);
        if (distanceAt(vol, start + tm * offset) <= eps) t1 = tm; else t0 = tm;
    }
    return start + t1 * offset;
}

// Light visibility at a hit: trace from where the ray towards the light leaves the top of the
// volume back down to the hit; landing short of it means something in between casts a shadow.
// `bias` (voxels) keeps a hit that is still a little above the surface from shadowing itself.
float traceShadow(sampler3D vol, vec3 hit, vec3 toLightTex, int iterations, float bias, float softness) {
    if (toLightTex.z <= 1e-4) return 0.0;
    vec3 offset = traceOffset(vol, -toLightTex);
    vec3 top = hit + toLightTex * ((1.0 - hit.z) / toLightTex.z);
    int steps;
    vec3 land = traceDistance(vol, top, offset, iterations, steps);
    float gap = (land.z - hit.z) * float(textureSize(vol, 0).z);  // in voxels
    return 1.0 - smoothstep(bias, bias + max(softness, 1e-3), gap);
}
#endif
