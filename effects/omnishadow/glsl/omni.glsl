// Omnidirectional shadow maps (TECHNIQUES §7): the virtual cube (a 3x2 depth atlas of six
// 1024² faces looked up through an indirection cube) and the real depth cube it stands in for.
// Face order and face selection follow GL: +X, -X, +Y, -Y, +Z, -Z.
#ifndef OMNI_GLSL
#define OMNI_GLSL

// Keep in step with cube_near / cube_far of the `real_cube` pass in effect.yaml: both maps store
// the same window depth for a point, alpha + beta / ma, so one reference serves both.
const float SHADOW_NEAR = 0.05;
const float SHADOW_FAR = 20.0;
const float FACE_SIZE = 1024.0;
const vec2 ATLAS_SIZE = vec2(3072.0, 2048.0);  // three faces across, two up
const float REAL_CUBE_SIZE = 1024.0;

/// @group("Atlas") @range(0.9, 1) @step(0.001) @label("FOV factor k")
/// @tip("Lookups use k times the face: the outer (1 - k)/2 of each side is the guard band PCF may read [talk: 0.989]")
uniform float atlasFactor = 0.989;

// Which face a direction selects (the major axis; ties go to X, then Y, as the GL table reads).
int cubeFace(vec3 d) {
    vec3 a = abs(d);
    if (a.x >= a.y && a.x >= a.z) return d.x >= 0.0 ? 0 : 1;
    if (a.y >= a.z) return d.y >= 0.0 ? 2 : 3;
    return d.z >= 0.0 ? 4 : 5;
}

// (sc, tc, ma) of d on face f from the GL table, ma signed along the face's axis: the face
// sees a point in front of it when ma > 0, at a = sc/ma, b = tc/ma.
vec3 faceCoords(int f, vec3 d) {
    if (f == 0) return vec3(-d.z, -d.y, d.x);
    if (f == 1) return vec3(d.z, -d.y, -d.x);
    if (f == 2) return vec3(d.x, d.z, d.y);
    if (f == 3) return vec3(d.x, -d.z, -d.y);
    if (f == 4) return vec3(d.x, -d.y, d.z);
    return vec3(-d.x, -d.y, -d.z);
}

// The talk's indirection value: face f's tile at column f mod 3, row f div 3, squeezed by k.
vec2 atlasUV(int f, vec2 ab, float k) {
    vec2 tile = vec2(float(f % 3), float(f / 3));
    return (tile * FACE_SIZE + FACE_SIZE * (0.5 + 0.5 * k * ab)) / ATLAS_SIZE;
}

// The exact alternative to the indirection cube: face, a and b computed here.
vec2 exactAtlasUV(vec3 L, float k) {
    int f = cubeFace(L);
    vec3 c = faceCoords(f, L);
    return atlasUV(f, c.xy / c.z, k);
}

// d_ref = alpha + beta / max(|L|): the window depth a 90° (or wider: the FOV only scales x and y)
// perspective face with near n and far f writes for a point at distance ma along its axis.
float depthRef(vec3 L) {
    float ma = max(max(abs(L.x), abs(L.y)), abs(L.z));
    float n = SHADOW_NEAR, f = SHADOW_FAR;
    return 0.5 * (f + n) / (f - n) + 0.5 - f * n / ((f - n) * ma);
}

// Tap offsets in texels: 1 tap, a 2x2 box (4) or a 4x4 box (16), centred on the lookup.
int pcfCount(int pcf) { return pcf == 0 ? 1 : (pcf == 1 ? 4 : 16); }
vec2 pcfOffset(int pcf, int i) {
    if (pcf == 0) return vec2(0.0);
    int n = pcf == 1 ? 2 : 4;
    return vec2(float(i % n), float(i / n)) - 0.5 * float(n - 1);
}

// Virtual cube: raw depth from the atlas (NEAREST), compared in the shader, `pcf` taps averaged.
float atlasShadow(sampler2D atlas, vec2 uv, float ref, int pcf) {
    float lit = 0.0;
    int n = pcfCount(pcf);
    for (int i = 0; i < n; ++i) {
        float stored = texture(atlas, uv + pcfOffset(pcf, i) / ATLAS_SIZE).r;
        lit += ref <= stored ? 1.0 : 0.0;
    }
    return lit / float(n);
}

// Real depth cube: the hardware compare of samplerCubeShadow; PCF taps step one texel of the
// selected face along its two in-plane axes.
float cubeShadow(samplerCubeShadow cube, vec3 L, float ref, int pcf) {
    int f = cubeFace(L);
    float ma = max(max(abs(L.x), abs(L.y)), abs(L.z));
    vec3 e1 = f < 2 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
    vec3 e2 = f < 2 ? vec3(0.0, 1.0, 0.0) : (f < 4 ? vec3(0.0, 0.0, 1.0) : vec3(0.0, 1.0, 0.0));
    float step = 2.0 * ma / REAL_CUBE_SIZE;
    float lit = 0.0;
    int n = pcfCount(pcf);
    for (int i = 0; i < n; ++i) {
        vec2 o = pcfOffset(pcf, i) * step;
        lit += texture(cube, vec4(L + o.x * e1 + o.y * e2, ref));
    }
    return lit / float(n);
}

#endif
