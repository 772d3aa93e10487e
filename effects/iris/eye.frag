// The Luna eye [talk], ray traced in the eyeball mesh's fragment shader. The view ray through the
// fragment hits the unit eyeball (local gaze +Y) at p; inside the iris cap (dot(p, gaze) above the
// threshold) it is refracted by the cornea (eta = 1/n) and traced to an iris sphere through the limbus
// ring, hit q. The lighting parameters of sclera and iris are blended across the limbus, the result
// is lit once: ambient + spot (shadowed by 4x4 PCF at the traced point) + two points, plus the
// cornea's Fresnel reflection of the environment cube. Output is HDR (the x6 highlight survives).
#include "glsl/lights.glsl"
#include "glsl/shadow.glsl"
#include "glsl/debug.glsl"

in vec3 v_worldPos;
out vec4 fragColor;

uniform vec3 u_cameraPosition;

/// @group("Gaze") @range(-60, 60) @label("Gaze yaw, pitch (degrees)")
uniform vec2 gaze = vec2(0.0, 0.0);

/// @group("Cornea") @range(0.7, 0.9) @step(0.001) @label("Iris threshold")
/// @tip("dot(normalize(p), gaze) above this is iris; 0.805 in the talk")
uniform float irisThreshold = 0.805;
uniform float limbusWidth = 0.01;  // @range(0, 0.05) @group("Cornea") @label("Limbus blend width")
uniform float eta = 0.727;         // @range(0.70, 0.76) @group("Cornea") @tip("1 / index of refraction of the cornea")
uniform float specExponent = 4000.0;  // @range(500, 10000) @log @group("Cornea") @label("Specular exponent")
uniform float specMultiplier = 6.0;   // @range(1, 10) @group("Cornea")
/// @group("Cornea") @range(0, 4) @label("Specular antialiasing")
/// @tip("Widens the pin-point highlight by the normal's variation within the pixel (0: off), so it does not flicker")
uniform float specularAA = 1.0;
uniform float f0 = 0.025;             // @range(0.02, 0.06) @group("Cornea") @label("Fresnel F0")
uniform samplerCube envMap;
uniform float envIntensity = 1.0;     // @range(0, 4) @group("Cornea") @label("Reflection intensity")

uniform vec3 irisColor = vec3(0.09, 0.14, 0.2);       // @color @group("Iris") @label("Iris colour (outer)")
uniform vec3 irisInnerColor = vec3(0.15, 0.16, 0.16);  // @color @group("Iris") @label("Iris colour (around the pupil)")
uniform vec3 irisRimColor = vec3(0.01, 0.015, 0.025);    // @color @group("Iris") @label("Limbal ring colour")
uniform float limbalDarkening = 0.8;  // @range(0, 1) @group("Iris") @tip("Strength of the soft dark ring at the limbus")
uniform float limbalWidth = 0.035;    // @range(0.005, 0.1) @group("Iris") @tip("Width of the limbal ring, in units of dot(p, gaze)")
uniform float pupilRadius = 0.32;  // @range(0.1, 0.7) @group("Iris") @label("Pupil radius (dilation)") @tip("In units of the iris radius")
uniform float irisDome = 0.06;     // @range(0, 0.1) @group("Iris") @tip("How far the iris bulges towards the cornea")
uniform float fibreDetail = 48.0;  // @range(8, 128) @step(1) @group("Iris") @tip("Fibres around the iris (whole number: the pattern is periodic)")
uniform bool useIrisMap = false;   // @group("Iris") @tip("Use the iris texture (a photograph) instead of the procedural pattern")
uniform sampler2D irisMap;         // @texture("textures/iris.png") @group("Iris")
uniform float irisMapPupil = 0.3;  // @range(0.05, 0.7) @group("Iris") @tip("Pupil radius in the texture, as a fraction of its iris")

uniform vec3 scleraColor = vec3(0.62, 0.56, 0.52);  // @color @group("Sclera")
uniform float scleraSpecular = 1.5;    // @range(0, 6) @group("Sclera") @tip("The wet sclera's highlight strength")
uniform float scleraExponent = 600.0;  // @range(10, 4000) @log @group("Sclera")
uniform bool showVeins = true;   // @group("Sclera")
uniform float veinAmount = 0.6;  // @range(0, 1) @group("Sclera")
uniform vec3 veinColor = vec3(0.7, 0.12, 0.1);  // @color @group("Sclera")
uniform sampler2D veinMap;

const float TAU = 6.28318531;

// Radius of the limbus ring, where the iris cap meets the unit eyeball: 0.593 at the talk's 0.805.
float irisRim() {
    return sqrt(max(1.0 - irisThreshold * irisThreshold, 1e-6));
}

mat3 gazeBasis() {
    // Columns map eye space (gaze = +Y) to world space; default gaze looks at +Z (the camera).
    float yaw = radians(gaze.x), pitch = radians(gaze.y);
    vec3 fwd = normalize(vec3(sin(yaw) * cos(pitch), sin(pitch), cos(yaw) * cos(pitch)));
    vec3 right = normalize(cross(vec3(0.0, 1.0, 0.0), fwd));
    if (abs(fwd.y) > 0.999) right = vec3(1.0, 0.0, 0.0);
    vec3 up = cross(fwd, right);
    return mat3(right, fwd, -up);
}

uint hashu(uint x) {
    x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
    return x;
}

float lattice(int x, int y) {
    return float(hashu(uint(x + 4096) + hashu(uint(y + 4096)))) / 4294967295.0;
}

// Value noise whose lattice wraps every `period` cells in x: continuous across the wrap, so a
// pattern indexed by angle * period / 2pi has no seam at angle 0 = 2pi.
float periodicNoise(vec2 p, int period) {
    vec2 i = floor(p), f = fract(p);
    vec2 u = f * f * (3.0 - 2.0 * f);
    float per = float(period);
    int x0 = int(i.x - per * floor(i.x / per));  // floor modulo (GLSL's % is undefined for negatives)
    int x1 = x0 + 1 == period ? 0 : x0 + 1;
    int y0 = int(i.y);
    return mix(mix(lattice(x0, y0), lattice(x1, y0), u.x), mix(lattice(x0, y0 + 1), lattice(x1, y0 + 1), u.x), u.y);
}

// The iris pattern at iris-plane point q (in units where the limbus ring has radius 1): fibres
// periodic in angle, a collarette, crypts; the fibres stretch with the pupil (dilation).
vec3 irisAlbedo(vec2 q) {
    float r = length(q);
    float a = atan(q.y, q.x) / TAU;  // turns, -0.5..0.5
    float band = clamp((r - pupilRadius) / max(1.0 - pupilRadius, 1e-3), 0.0, 1.0);
    vec3 col;
    if (useIrisMap) {
        float rt = irisMapPupil + band * (1.0 - irisMapPupil);
        vec2 dir = r > 1e-6 ? q / r : vec2(1.0, 0.0);
        col = pow(texture(irisMap, 0.5 + 0.5 * rt * dir).rgb, vec3(2.2));
    } else {
        int n = max(int(fibreDetail + 0.5), 1);
        float fibres = periodicNoise(vec2(a * float(n), band * 6.0), n) * 0.6
                     + periodicNoise(vec2(a * float(2 * n) + 17.0, band * 14.0), 2 * n) * 0.4;
        float collar = 0.28 + 0.05 * periodicNoise(vec2(a * 9.0, 3.0), 9);
        float crypts = smoothstep(0.62, 0.85, periodicNoise(vec2(a * 20.0, band * 4.0 + 5.0), 20))
                     * smoothstep(collar, collar + 0.1, band) * smoothstep(0.95, 0.6, band);
        col = mix(irisInnerColor, irisColor, smoothstep(collar - 0.05, collar + 0.08, band));
        col *= 0.55 + 0.9 * fibres;
        col *= 1.0 - 0.45 * crypts;
        float ring = (band - collar) / 0.04;
        col += 0.12 * irisInnerColor * exp(-ring * ring);
    }
    float pupilEdge = smoothstep(pupilRadius - 0.015, pupilRadius + 0.005, r);
    return mix(vec3(0.006), col, pupilEdge);
}

// Sclera vessels: the tiling vein texture wrapped around the gaze axis (u: azimuth, v: polar angle),
// fading out before the limbus. Gradients are taken from the wrapped coordinate, so the azimuth's
// jump does not pick a blurry mip level along one meridian.
float scleraVeins(vec3 n) {
    float phi = atan(n.z, n.x) / TAU;
    float theta = acos(clamp(n.y, -1.0, 1.0)) / 3.14159265;
    vec2 uv = vec2(phi * 3.0, theta * 2.5);
    vec2 dx = dFdx(uv), dy = dFdy(uv);
    dx.x -= 3.0 * round(dx.x / 3.0);
    dy.x -= 3.0 * round(dy.x / 3.0);
    float v = textureGrad(veinMap, uv, dx, dy).r;
    return v * smoothstep(irisThreshold - 0.04, irisThreshold - 0.22, n.y);
}

void main() {
    vec3 ro = u_cameraPosition;
    vec3 rd = normalize(v_worldPos - ro);
    float b = dot(ro, rd);
    float disc = b * b - (dot(ro, ro) - 1.0);
    if (disc < 0.0) discard;  // the mesh is a little larger than the traced ball
    mat3 toWorld = gazeBasis();
    mat3 toEye = transpose(toWorld);
    vec3 pw = ro + (-b - sqrt(disc)) * rd;  // hit on the eyeball, world space
    vec3 p = toEye * pw;
    vec3 dir = toEye * rd;
    vec3 N = normalize(p);
    vec3 V = -dir;

    // Iris: refract into the eye and intersect the iris sphere through the limbus ring. The iris is
    // a sphere cap through the ring whose apex sits irisDome above it: centre (0, yc, 0),
    // r2^2 = rim^2 + (threshold - yc)^2.
    vec3 T = refract(dir, N, eta);
    bool cannotLeave = dot(T, T) == 0.0;  // total internal reflection: impossible for eta < 1
    float rim = irisRim();
    float dome = max(irisDome, 0.005);  // keeps r2^2 within float precision
    float r2 = (rim * rim + dome * dome) / (2.0 * dome);
    vec3 c2 = vec3(0.0, irisThreshold + dome - r2, 0.0);
    float bb = dot(T, p - c2);
    float cc = dot(p - c2, p - c2) - r2 * r2;
    float hd = bb * bb - cc;
    float t = hd > 0.0 ? -bb - sqrt(hd) : 0.0;
    if (t < 0.0) t = -bb + sqrt(max(hd, 0.0));
    vec3 q = p + t * T;
    vec3 irisN = normalize(q - c2);
    float delta = max(limbusWidth, 1e-4);  // smoothstep with equal edges is undefined
    float beta = smoothstep(irisThreshold - delta, irisThreshold + delta, N.y);

    // Limbus blend of the four lighting parameters (normal, diffuse, specular colour, exponent).
    float veins = showVeins ? veinAmount * scleraVeins(N) : 0.0;
    vec3 sclera = mix(scleraColor, veinColor, veins);
    vec3 iris = beta > 0.0 ? irisAlbedo(q.xz / rim) : vec3(0.0);
    vec3 kd = mix(sclera, iris, beta);
    float limbal = (N.y - irisThreshold) / limbalWidth;  // a soft ring centred on the limbus, both sides
    kd = mix(kd, irisRimColor, limbalDarkening * exp(-limbal * limbal));
    Surface s = Surface(normalize(mix(N, irisN, beta)), N, kd,
                        vec3(mix(scleraSpecular, specMultiplier, beta)), mix(scleraExponent, specExponent, beta));

    // Spot shadows from the traced point: q for the iris under the cornea, p for the cornea itself.
    mat4 spotVP = spotViewProjection();
    vec3 qw = toWorld * q;
    float shadowP = spotShadow(spotVP, pw);
    float shadowQ = beta > 0.0 ? spotShadow(spotVP, qw) : shadowP;
    vec3 Vw = -rd;
    vec2 lobe = antialiasedLobe(toWorld * s.N, s.expo, specularAA);  // the cornea's pin-point highlight, per pixel
    Surface sw = Surface(toWorld * s.N, toWorld * N, s.kd, s.ks * lobe.y, lobe.x);  // lit in world space
    vec3 color = lightSurface(sw, mix(pw, qw, beta), pw, Vw, mix(shadowP, shadowQ, beta), shadowP);

    float F = f0 + (1.0 - f0) * pow(1.0 - max(dot(N, V), 0.0), 5.0);
    color += F * envIntensity * texture(envMap, reflect(rd, toWorld * N)).rgb;
    if (cannotLeave && beta > 0.0) color = vec3(0.0, 0.0, 1.0);  // the talk's "light cannot leave" colour

    if (debugView == 1) color = T * 0.5 + 0.5;
    else if (debugView == 2) color = vec3(0.5 + 0.5 * q.xz / rim, 0.0);
    else if (debugView == 3) color = vec3(F);
    else if (debugView == 4) color = vec3(beta);
    else if (debugView == 5) color = q * 0.5 + 0.5;
    else if (debugView == 6) color = vec3(shadowQ);
    else if (debugView == 7) color = vec3(shadowP);
    else if (debugView == 8) color = vec3(shadowP, shadowQ, 0.0);
    else if (debugView == 9) {
        vec3 L = normalize(spotPosition - pw);
        color = vec3(s.ks.x * blinn(toWorld * N, L, Vw, s.expo));
    }
    else if (debugView == 10) color = kd;
    else if (debugView == 11) color = vec3(veins);
    fragColor = vec4(color, 1.0);
}
