// Cube-map geometry for fullscreen passes over cube faces, and the cylindrical blur of the
// indirect-lighting cube (TECHNIQUES §5). Face order +X, -X, +Y, -Y, +Z, -Z (GL).
#ifndef INDIRECT_CUBE_GLSL
#define INDIRECT_CUBE_GLSL

// Direction of the texel at (s, t) of a face, from the GL face-selection table read backwards
// (sc, tc are s, t mapped to -1..1). Unnormalised: the major component is +-1.
vec3 cubeFaceDirection(int face, vec2 st) {
    vec2 c = st * 2.0 - 1.0;
    if (face == 0) return vec3(1.0, -c.y, -c.x);
    if (face == 1) return vec3(-1.0, -c.y, c.x);
    if (face == 2) return vec3(c.x, 1.0, c.y);
    if (face == 3) return vec3(c.x, -1.0, -c.y);
    if (face == 4) return vec3(c.x, -c.y, 1.0);
    return vec3(-c.x, -c.y, -1.0);
}

// Rodrigues: d rotated by phi (radians) around the unit axis a.
vec3 rotateAround(vec3 d, vec3 a, float phi) {
    float c = cos(phi);
    return d * c + cross(a, d) * sin(phi) + a * dot(a, d) * (1.0 - c);
}

// Gaussian weight of tap k of n, at angle phi_k = halfAngle * (2k/(n-1) - 1) (symmetric angles).
float blurAngle(int k, int n, float halfAngle) {
    return n > 1 ? halfAngle * (2.0 * float(k) / float(n - 1) - 1.0) : 0.0;
}

float blurWeight(float phi, float sigma) {
    float x = phi / sigma;
    return exp(-0.5 * x * x);
}

// One cylindrical pass: out(d) = sum_k w_k src(Rot_axis(phi_k) d), weights normalised to 1.
// No blur at the axis' poles (the rotation leaves them fixed), hence three passes X, Y, Z.
// This is the reference: one fetch per tap.
vec4 cylinderBlur(samplerCube src, vec3 d, vec3 axis, float halfAngle, int taps, float sigmaFraction) {
    int n = max(taps, 1);
    float sigma = max(sigmaFraction * halfAngle, 1e-4);
    vec4 sum = vec4(0.0);
    float total = 0.0;
    for (int k = 0; k < n; ++k) {
        float phi = blurAngle(k, n, halfAngle);
        float w = blurWeight(phi, sigma);
        sum += w * texture(src, rotateAround(d, axis, phi));
        total += w;
    }
    return sum / total;
}

// The same kernel with neighbouring taps merged in pairs (the bilinear trick): taps j and j+1
// on one side of the centre become one fetch at their weight-averaged angle carrying both
// weights, so n taps cost about n/2 fetches. Pairs are taken outwards from the centre on both
// sides, keeping the kernel symmetric. Filtering is linear between texel centres, so a pair
// whose taps lie within about a texel of each other reads what the two fetches would; the
// blur therefore runs on a cube small enough that the taps are about a texel apart.
vec4 cylinderBlurMerged(samplerCube src, vec3 d, vec3 axis, float halfAngle, int taps, float sigmaFraction) {
    int n = max(taps, 1);
    float sigma = max(sigmaFraction * halfAngle, 1e-4);
    float step = n > 1 ? 2.0 * halfAngle / float(n - 1) : 0.0;
    bool odd = (n % 2) == 1;
    int side = n / 2;                 // taps on each side of the centre
    float first = odd ? step : 0.5 * step;  // angle of the innermost side tap
    vec4 sum = vec4(0.0);
    float total = 0.0;
    if (odd) {
        sum = texture(src, d);
        total = 1.0;  // blurWeight(0)
    }
    for (int j = 0; j < side; j += 2) {
        float a = first + float(j) * step;
        float wa = blurWeight(a, sigma);
        float phi = a;
        float w = wa;
        if (j + 1 < side) {
            float b = a + step;
            float wb = blurWeight(b, sigma);
            w = wa + wb;
            phi = (wa * a + wb * b) / w;
        }
        sum += w * (texture(src, rotateAround(d, axis, phi)) + texture(src, rotateAround(d, axis, -phi)));
        total += 2.0 * w;
    }
    return sum / total;
}

#endif
