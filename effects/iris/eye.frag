// The Luna eye [talk], ray traced in the eyeball mesh's fragment shader. The view ray through the
// fragment hits the unit eyeball (local gaze +Y) at p; inside the iris cap (dot(p, gaze) above the
// threshold) it is refracted by the cornea (eta = 1/n) and traced to an iris sphere through the limbus
// ring, hit q. The lighting parameters of sclera and iris are blended across the limbus, the result
// is lit once: ambient + spot (shadowed by 4x4 PCF at the traced point) + two points, plus the
// cornea's Fresnel reflection of the environment cube. Output is HDR (the x6 highlight survives).
#include "glsl/gaze.glsl"
#include "glsl/lights.glsl"
#include "glsl/shadow.glsl"
#include "glsl/tonemap.glsl"
#include "glsl/iris.glsl"
#include "glsl/shadowbake.glsl"

#ifndef EYE_PART
#define EYE_PART 0  // 0: the whole ball; 1: the sclera part; 2: the iris part (see eye.vert)
#endif
#ifndef SHADOW_BAKE
#define SHADOW_BAKE 0  // 1 (the iris part only): spot shadows from the shadow_bake pass's grid
#endif
#ifndef ENV_LOD
#define ENV_LOD 0  // 1: the reflection's mip level from the vertices (eye.vert), not per pixel
#endif
#if SHADOW_BAKE && EYE_PART != 2
#error "SHADOW_BAKE needs EYE_PART 2: the bake holds the iris part's points only"
#endif

in vec3 v_worldPos;
flat in mat3 v_toWorld;  // the gaze basis, eye space to world (eye.vert: uniform terms, built per vertex)
flat in mat4 v_spotVP;
flat in vec4 v_spotAxisOuter;
flat in float v_spotInner;
#if ENV_LOD
in float v_envLod;
#endif
layout(location = 0) out vec4 fragColor;     // HDR
layout(location = 1) out vec4 displayColor;  // tone mapped (glsl/tonemap.glsl)

uniform vec3 u_cameraPosition;

uniform float eta = 0.727;         // @range(0.70, 0.76) @group("Cornea") @tip("1 / index of refraction of the cornea")
uniform float specExponent = 4000.0;  // @range(500, 10000) @log @group("Cornea") @label("Specular exponent")
uniform float specMultiplier = 6.0;   // @range(1, 10) @group("Cornea")
/// @group("Cornea") @range(0, 4) @label("Specular antialiasing")
/// @tip("Widens the pin-point highlight by the normal's variation within the pixel (0: off), so it does not flicker")
uniform float specularAA = 1.0;
uniform float f0 = 0.025;             // @range(0.02, 0.06) @group("Cornea") @label("Fresnel F0")
uniform samplerCube envMap;
uniform float envIntensity = 1.0;     // @range(0, 4) @group("Cornea") @label("Reflection intensity")

uniform vec3 irisRimColor = vec3(0.01, 0.015, 0.025);    // @color @group("Iris") @label("Limbal ring colour")
uniform float limbalDarkening = 0.8;  // @range(0, 1) @group("Iris") @tip("Strength of the soft dark ring at the limbus")
uniform float limbalWidth = 0.035;    // @range(0.005, 0.1) @group("Iris") @tip("Width of the limbal ring, in units of dot(p, gaze)")

uniform vec3 scleraColor = vec3(0.62, 0.56, 0.52);  // @color @group("Sclera")
uniform float scleraSpecular = 1.5;    // @range(0, 6) @group("Sclera") @tip("The wet sclera's highlight strength")
uniform float scleraExponent = 600.0;  // @range(10, 4000) @log @group("Sclera")
uniform bool showVeins = true;   // @group("Sclera")
uniform float veinAmount = 0.6;  // @range(0, 1) @group("Sclera")
uniform vec3 veinColor = vec3(0.7, 0.12, 0.1);  // @color @group("Sclera")
uniform sampler2D veinMap;
uniform sampler2D irisPatternMap;  // baked by the iris_pattern pass (glsl/iris.glsl)
uniform sampler2D shadowBakeMap;   // baked by the shadow_bake pass (shadow_bake.frag), read with SHADOW_BAKE 1

const float TAU = 6.28318531;
const float PI = 3.14159265;

// Radius of the limbus ring, where the iris cap meets the unit eyeball: 0.593 at the talk's 0.805.
float irisRim() {
    return sqrt(max(1.0 - irisThreshold * irisThreshold, 1e-6));
}

// The iris at iris-plane point q (in units where the limbus ring has radius 1): the baked iris
// (procedural or the photograph, dilated by the bake) and its spot shadow at the traced q
// (iris_pattern.frag), one fetch; the pupil's edge, sharp, per pixel.
vec4 irisAt(vec2 q) {
    vec4 baked = textureLod(irisPatternMap, q * 0.5 + 0.5, 0.0);
    float pupilEdge = smoothstep(pupilRadius - 0.015, pupilRadius + 0.005, length(q));
    return vec4(mix(vec3(0.006), baked.rgb, pupilEdge), baked.a);
}

// Sclera vessels: the tiling vein texture wrapped around the gaze axis (u: azimuth, v: polar angle),
// fading out before the limbus. Its gradients come from the normal's screen derivatives through
// the chain rule, so the azimuth's jump does not pick a blurry mip along one meridian, and the
// lookup can sit in a branch (veins only where they show).
float scleraVeins(vec3 n, vec3 dndx, vec3 dndy) {
    float rxz2 = max(n.x * n.x + n.z * n.z, 1e-6);  // = 1 - n.y^2 on the unit ball
    vec2 uv = vec2(atan(n.z, n.x) / TAU * 3.0, acos(clamp(n.y, -1.0, 1.0)) / PI * 2.5);
    vec2 g = vec2(3.0 / (TAU * rxz2), -2.5 / (PI * sqrt(rxz2)));
    vec2 dx = g * vec2(n.x * dndx.z - n.z * dndx.x, dndx.y);
    vec2 dy = g * vec2(n.x * dndy.z - n.z * dndy.x, dndy.y);
    float v = textureGrad(veinMap, uv, dx, dy).r;
    float top = partSplit();  // zero from here up: the iris part has no veins
    return v * smoothstep(top, top - 0.18, n.y);
}

// Specular antialiasing (Kaplanyan and Hoffman 2016, after Toksvig): a normal that varies within
// a pixel widens the lobe the pixel sees. The Blinn-Phong exponent n is read as a roughness,
// alpha^2 = 2 / (n + 2); the screen-space derivatives of N give the normal's variance over the
// pixel, sigma^2 = (|dN/dx|^2 + |dN/dy|^2) / 8, and alpha^2 grows by min(2 strength sigma^2, 0.18).
// Returns (n', (n' + 2) / (n + 2)): the widened exponent, and the factor that keeps the
// unnormalised lobe's energy, so the pixel gets the mean of its highlight instead of a sparkle.
// strength 0 returns (n, 1).
vec2 antialiasedLobe(vec3 N, float n, float strength) {
    vec3 dx = dFdx(N), dy = dFdy(N);
    float a2 = min(2.0 / (n + 2.0) + min(strength * 0.25 * (dot(dx, dx) + dot(dy, dy)), 0.18), 1.0);
    float widened = max(2.0 / a2 - 2.0, 0.0);
    return vec2(widened, (widened + 2.0) / (n + 2.0));
}

void main() {
    vec3 ro = u_cameraPosition;
    vec3 rd = normalize(v_worldPos - ro);
    float b = dot(ro, rd);
    float disc = b * b - (dot(ro, ro) - 1.0);
    if (disc < 0.0) discard;  // the mesh is a little larger than the traced ball
    mat3 toWorld = v_toWorld;
    mat3 toEye = transpose(toWorld);
    vec3 pw = ro + (-b - sqrt(disc)) * rd;  // hit on the eyeball, world space
    vec3 p = toEye * pw;
    vec3 dir = toEye * rd;
    vec3 N = normalize(p);
    vec3 V = -dir;
#if EYE_PART == 1
    if (N.y >= partSplit()) discard;  // the iris part draws it
#elif EYE_PART == 2
    if (N.y < partSplit()) discard;
#endif

    float rim = irisRim();
#if EYE_PART == 1
    // Below the split the limbus blend is 0: nothing refracts, q is p.
    vec3 T = vec3(0.0), q = p, irisN = N;
    bool cannotLeave = false;
    float beta = 0.0;
#else
    // Iris: refract into the eye and intersect the iris sphere through the limbus ring. The iris is
    // a sphere cap through the ring whose apex sits irisDome above it: centre (0, yc, 0),
    // r2^2 = rim^2 + (threshold - yc)^2.
    vec3 T = refract(dir, N, eta);
    bool cannotLeave = dot(T, T) == 0.0;  // total internal reflection: impossible for eta < 1
    vec2 sphere = irisSphere();
    float r2 = sphere.y;
    vec3 c2 = vec3(0.0, sphere.x, 0.0);
    float bb = dot(T, p - c2);
    float cc = dot(p - c2, p - c2) - r2 * r2;
    float hd = bb * bb - cc;
    float t = hd > 0.0 ? -bb - sqrt(hd) : 0.0;
    if (t < 0.0) t = -bb + sqrt(max(hd, 0.0));
    vec3 q = p + t * T;
    vec3 irisN = normalize(q - c2);
    float delta = max(limbusWidth, 1e-4);  // smoothstep with equal edges is undefined
    float beta = smoothstep(irisThreshold - delta, irisThreshold + delta, N.y);
    if (beta <= 0.0) q = p;  // outside the iris nothing is traced (as in the sclera part)
#if EYE_PART == 2
    if (beta <= 0.0) T = vec3(0.0);  // and the debug view shows no refraction there (grey), as the sclera part
#endif
#endif

    // Limbus blend of the four lighting parameters (normal, diffuse, specular colour, exponent).
    float veins = 0.0;
#if EYE_PART != 2
    if (showVeins) veins = veinAmount * scleraVeins(N, dFdx(N), dFdy(N));
#endif
    vec3 sclera = mix(scleraColor, veinColor, veins);
    vec4 irisQ = irisAt(q.xz / rim);  // a: the 4x4 PCF at q, baked
    vec3 iris = beta > 0.0 ? irisQ.rgb : vec3(0.0);
    vec3 kd = mix(sclera, iris, beta);
    float limbal = (N.y - irisThreshold) / limbalWidth;  // a soft ring centred on the limbus, both sides
    kd = mix(kd, irisRimColor, limbalDarkening * exp(-limbal * limbal));
    vec3 Nd = toWorld * normalize(mix(N, irisN, beta));  // diffuse normal
    vec3 Nc = toWorld * N;                               // the cornea's, for the highlight
    float ks = mix(scleraSpecular, specMultiplier, beta);
    float expo = mix(scleraExponent, specExponent, beta);
    vec2 widened = antialiasedLobe(Nc, expo, specularAA);  // the cornea's pin-point highlight, per pixel
    ks *= widened.y;
    expo = widened.x;

    // Light once, in world space: diffuse at P (the traced iris hit q under the cornea, blended
    // with p across the limbus like the other parameters), the highlight at the cornea point p.
    vec3 qw = toWorld * q;
    vec3 P = mix(pw, qw, beta);
    vec3 Vw = -rd;
    vec3 L;
    vec3 spotD = spotRadiance(P, v_spotAxisOuter, v_spotInner, L);
#if EYE_PART == 1
    vec3 Lc = L, spotS = spotD;
#else
    vec3 Lc;
    vec3 spotS = spotRadiance(pw, v_spotAxisOuter, v_spotInner, Lc);
#endif
    float lobe = ks * blinn(Nc, Lc, Vw, expo);

    // Spot shadows from the traced point: 4x4 PCF at q in the iris, at p on the sclera, blended
    // across the inner half of the limbus only: outside the cap the view ray enters the sclera, and
    // the iris sphere's hit there lies deep in the ball, in the eyeball's own shadow. The cornea's
    // highlight, at p, takes one bilinear fetch there (2x2) inside the limbus.
#if SHADOW_BAKE
    // The iris part, baked: the same PCF, at the grid points around q (with the iris, read above)
    // and p (shadow_bake.frag), one bilinear fetch each; across the inner half of the limbus the
    // two values blend.
    float bakeQ = irisQ.a;
    vec2 bakeP = texture(shadowBakeMap, shadowBakeUv(p, shadowBakeRadius())).rg;
    float shadowD = debugView == 7 ? bakeP.x : mix(bakeP.x, bakeQ, clamp((N.y - irisThreshold) / delta, 0.0, 1.0));
    float shadowS = beta > 0.0 ? bakeP.y : shadowD;
#else
#if EYE_PART == 1
    vec3 S = pw;
#else
    vec3 S = mix(pw, qw, clamp((N.y - irisThreshold) / delta, 0.0, 1.0));
#endif
    float shadowD = spotShadow(v_spotVP, debugView == 7 ? pw : S);
#if EYE_PART == 1
    float shadowS = shadowD;
#else
    float shadowS = beta > 0.0 ? spotShadowBilinear(v_spotVP, pw) : shadowD;
#endif
#endif

    vec3 color = kd * ambient + spotD * kd * wrapDiffuse(Nd, L) * shadowD + spotS * lobe * shadowS;
    color += point1Color * (kd * wrapDiffuse(Nd, normalize(point1Position - P))
                            + ks * blinn(Nc, normalize(point1Position - pw), Vw, expo));
    color += point2Color * (kd * wrapDiffuse(Nd, normalize(point2Position - P))
                            + ks * blinn(Nc, normalize(point2Position - pw), Vw, expo));

    float g = 1.0 - max(dot(N, V), 0.0);
    float F = f0 + (1.0 - f0) * (g * g) * (g * g) * g;
#if ENV_LOD
    color += F * envIntensity * textureLod(envMap, reflect(rd, Nc), v_envLod).rgb;  // mip level per vertex (eye.vert)
#else
    color += F * envIntensity * texture(envMap, reflect(rd, Nc)).rgb;
#endif
    if (cannotLeave && beta > 0.0) color = vec3(0.0, 0.0, 1.0);  // the talk's "light cannot leave" colour

    if (debugView == 1) color = T * 0.5 + 0.5;
    else if (debugView == 2) color = vec3(0.5 + 0.5 * q.xz / rim, 0.0);
    else if (debugView == 3) color = vec3(F);
    else if (debugView == 4) color = vec3(beta);
    else if (debugView == 5) color = q * 0.5 + 0.5;
    else if (debugView == 6 || debugView == 7) color = vec3(shadowD);
    else if (debugView == 8) color = vec3(shadowS, shadowD, 0.0);
    else if (debugView == 9) color = vec3(lobe);
    else if (debugView == 10) color = kd;
    else if (debugView == 11) color = vec3(veins);
    fragColor = vec4(color, 1.0);
    displayColor = toneMap(color);
}
