// Opacity shadow maps (Kim & Neumann 2001): OSM_SLICES slices of accumulated opacity seen from
// the light, four per RGBA target. Slice k holds the opacity of every hair fragment nearer the
// light than its far boundary b_k = (k + 1) / OSM_SLICES (light depth 0..1); a point between
// boundaries interpolates linearly (0 at depth 0), and the light reaching it is exp(-kappa Omega).
// The light looks along -lightDir from lightDir * shadowRange, orthographic over shadowExtent.
#define OSM_SLICES 16

uniform float shadowExtent = 1.8;  // @range(0.5, 4) @group("Shadow") @label("Light view half-width")
uniform float shadowRange = 2.0;   // @range(0.5, 4) @group("Shadow") @label("Light depth half-range")

mat3 lightBasis(vec3 towardLight) {
    vec3 f = normalize(towardLight);
    vec3 up = abs(f.y) > 0.99 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
    vec3 r = normalize(cross(up, f));
    return mat3(r, cross(f, r), f);
}

// (x, y) in -1..1 across the light view, z the light depth in 0..1 (0 nearest the light).
vec3 lightSpace(vec3 world, vec3 towardLight) {
    mat3 b = lightBasis(towardLight);
    vec3 l = transpose(b) * world;
    return vec3(l.xy / shadowExtent, (shadowRange - l.z) / (2.0 * shadowRange));
}

// What one fragment at light depth z adds to the 16 slices: alpha to each slice whose boundary lies beyond it.
void sliceContributions(float z, float alpha, out vec4 s0, out vec4 s1, out vec4 s2, out vec4 s3) {
    vec4 k = vec4(1.0, 2.0, 3.0, 4.0) / float(OSM_SLICES);
    s0 = alpha * step(vec4(z), k);
    s1 = alpha * step(vec4(z), k + 4.0 / float(OSM_SLICES));
    s2 = alpha * step(vec4(z), k + 8.0 / float(OSM_SLICES));
    s3 = alpha * step(vec4(z), k + 12.0 / float(OSM_SLICES));
}

float sliceValue(sampler2D o0, sampler2D o1, sampler2D o2, sampler2D o3, vec2 uv, int k) {
    if (k < 0) return 0.0;
    vec4 v = k < 4 ? texture(o0, uv) : k < 8 ? texture(o1, uv) : k < 12 ? texture(o2, uv) : texture(o3, uv);
    return v[k % 4];
}

// Omega at a world point: the opacity between the light and it, interpolated between slices.
float opacityAt(sampler2D o0, sampler2D o1, sampler2D o2, sampler2D o3, vec3 world, vec3 towardLight) {
    vec3 l = lightSpace(world, towardLight);
    vec2 uv = l.xy * 0.5 + 0.5;
    float x = clamp(l.z, 0.0, 1.0) * float(OSM_SLICES) - 1.0;  // position among the slice boundaries
    int k = int(floor(x));
    float a = sliceValue(o0, o1, o2, o3, uv, k);
    float b = sliceValue(o0, o1, o2, o3, uv, min(k + 1, OSM_SLICES - 1));
    return mix(a, b, x - floor(x));
}
