// The shader-ball stage: analytic hits, sphere soft shadows and occlusion, the colour chart.
#ifndef FXLAB_STAGE_GLSL
#define FXLAB_STAGE_GLSL

const int HIT_NONE = 0;
const int HIT_BALL = 1;
const int HIT_GREY = 2;
const int HIT_CHROME = 3;
const int HIT_CHART = 4;
const int HIT_GROUND = 5;

// reference spheres, in units of the ball's radius; the grey one is 18% grey (linear albedo)
const float GREY_RADIUS = 0.35;
const float CHROME_RADIUS = 0.35;
const float GREY_ALBEDO = 0.18;
const float CHROME_F0 = 0.55;  // polished chromium's reflectance at normal incidence

// ColorChecker classic, 24 patches row by row from dark skin to black: the published sRGB
// (D65) 8-bit values made linear with the sRGB transfer function.
const vec3 CHART[24] = vec3[24](
    vec3(0.17144, 0.08438, 0.05781),
    vec3(0.53948, 0.30499, 0.22323),
    vec3(0.12214, 0.19462, 0.33716),
    vec3(0.09531, 0.14996, 0.05613),
    vec3(0.23455, 0.21586, 0.43966),
    vec3(0.13563, 0.50888, 0.40198),
    vec3(0.67244, 0.20864, 0.02519),
    vec3(0.08022, 0.10462, 0.38133),
    vec3(0.53328, 0.10224, 0.12477),
    vec3(0.11193, 0.04519, 0.14996),
    vec3(0.33716, 0.50289, 0.05127),
    vec3(0.74540, 0.36625, 0.02732),
    vec3(0.03955, 0.04667, 0.30499),
    vec3(0.06125, 0.29614, 0.06663),
    vec3(0.42869, 0.03689, 0.04519),
    vec3(0.79910, 0.57112, 0.01370),
    vec3(0.49693, 0.09306, 0.30054),
    vec3(0.00243, 0.23455, 0.35640),
    vec3(0.89627, 0.89627, 0.88792),
    vec3(0.57758, 0.57758, 0.57758),
    vec3(0.35153, 0.35153, 0.35153),
    vec3(0.19462, 0.19462, 0.19120),
    vec3(0.09084, 0.09084, 0.09084),
    vec3(0.03434, 0.03434, 0.03434)
);
const vec3 CHART_BORDER = vec3(0.02);

// The chart stands on the ground behind and to the left of the ball, turned 25 degrees about +Y
// (towards the default camera); lengths are in units of the ball's radius.
const vec3 CHART_ORIGIN = vec3(-2.78, 0.0, 0.19);  // bottom-left corner, on the ground
const vec3 CHART_RIGHT = vec3(0.906308, 0.0, -0.422618);
const vec3 CHART_NORMAL = vec3(0.422618, 0.0, 0.906308);
const float CHART_WIDTH = 1.4;  // 6 columns
const float CHART_HEIGHT = 0.93; // 4 rows

// Distance along the ray to the sphere's front, or -1 when it misses.
float sphereHit(vec3 ro, vec3 rd, vec3 c, float r) {
    vec3 oc = ro - c;
    float b = dot(oc, rd);
    float h = b * b - (dot(oc, oc) - r * r);
    if (h < 0.0) return -1.0;
    float t = -b - sqrt(h);
    return t > 0.0 ? t : -1.0;
}

// The chart quad (scaled by the ball radius s, standing on y = ground): distance and uv in [0, 1]^2.
float chartHit(vec3 ro, vec3 rd, float ground, float s, out vec2 uv) {
    uv = vec2(-1.0);
    vec3 o = CHART_ORIGIN * s + vec3(0.0, ground, 0.0);
    float dn = dot(rd, CHART_NORMAL);
    if (abs(dn) < 1e-6) return -1.0;
    float t = dot(o - ro, CHART_NORMAL) / dn;
    if (t <= 0.0) return -1.0;
    vec3 p = ro + t * rd - o;
    vec2 q = vec2(dot(p, CHART_RIGHT) / (CHART_WIDTH * s), p.y / (CHART_HEIGHT * s));
    if (q.x < 0.0 || q.x > 1.0 || q.y < 0.0 || q.y > 1.0) return -1.0;
    uv = q;
    return t;
}

vec3 chartNormal() { return CHART_NORMAL; }

// Patch colour at uv (row 0 at the top, as the chart is printed), the dark border between patches.
vec3 chartAlbedo(vec2 uv) {
    vec2 cells = uv * vec2(6.0, 4.0);
    vec2 f = fract(cells);
    if (f.x < 0.08 || f.x > 0.92 || f.y < 0.08 || f.y > 0.92) return CHART_BORDER;
    int col = int(min(floor(cells.x), 5.0));
    int row = 3 - int(min(floor(cells.y), 3.0));
    return CHART[row * 6 + col];
}

// Light reaching p along L past a sphere: 1 unshadowed, 0 in the umbra; the penumbra widens with
// the distance to the sphere (k is the light's angular size), which gives a sharp contact.
float sphereSoftShadow(vec3 p, vec3 L, vec3 c, float r, float k) {
    vec3 oc = c - p;
    float t = dot(oc, L);
    if (t <= 0.0) return 1.0;
    float d = sqrt(max(dot(oc, oc) - t * t, 0.0));
    return smoothstep(r - k * t, r + k * t, d);
}

// Cosine-weighted fraction of the sky hidden by a sphere from p with normal n (the far-field
// approximation cos(theta) * (r / distance)^2, exact for a sphere wholly above the horizon).
float sphereOcclusion(vec3 p, vec3 n, vec3 c, float r) {
    vec3 d = c - p;
    float l2 = dot(d, d);
    return clamp(max(dot(n, d) * inversesqrt(l2), 0.0) * r * r / l2, 0.0, 1.0);
}

#endif
