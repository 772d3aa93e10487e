// The Luna eye as one fullscreen pass: the eyeball is a unit sphere gazing along local +Y.
// Inside the iris cap (dot(p, +Y) > threshold) the view ray is refracted by the cornea and
// traced to an iris sphere through the limbus ring; the lighting parameters of sclera and
// iris are blended across the limbus and the result is lit once.

in vec2 v_uv;
out vec4 fragColor;

uniform mat4 u_viewInverse;
uniform mat4 u_projectionInverse;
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
uniform float f0 = 0.025;             // @range(0.02, 0.06) @group("Cornea") @label("Fresnel F0")

uniform vec3 irisColor = vec3(0.22, 0.42, 0.62);  // @color @group("Iris")
uniform vec3 irisRimColor = vec3(0.05, 0.08, 0.12);  // @color @group("Iris") @label("Limbal ring colour")
uniform float pupilRadius = 0.32;  // @range(0.1, 0.7) @group("Iris") @tip("In units of the iris radius")
uniform float irisDome = 0.06;     // @range(0, 0.1) @group("Iris") @tip("How far the iris bulges towards the cornea")
uniform float fibreDetail = 48.0;  // @range(8, 128) @step(1) @group("Iris")

uniform vec3 scleraColor = vec3(0.86, 0.80, 0.76);  // @color @group("Sclera")
uniform bool showVeins = true;   // @group("Sclera")
uniform float veinAmount = 0.5;  // @range(0, 1) @group("Sclera")

uniform vec3 lightDirection = vec3(0.4, 0.6, 0.8);  // @range(-1, 1) @group("Lights") @tip("Towards the key light")
uniform vec3 lightColor = vec3(1.0, 0.97, 0.92);    // @color @group("Lights")
uniform float wrap = 0.2;  // @range(0, 0.5) @group("Lights") @tip("Wrap diffuse (N.L + w) / (1 + w)")
uniform vec3 ambient = vec3(0.10, 0.11, 0.13);  // @color @group("Lights")

uniform int debugView = 0;  // @enum(Final, "Refracted direction", "Iris uv", Fresnel, "Limbus blend") @group("Debug")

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

float valueNoise(vec2 p) {
    vec2 i = floor(p), f = fract(p);
    vec2 u = f * f * (3.0 - 2.0 * f);
    uvec2 c = uvec2(ivec2(i) + 4096);
    float a = float(hashu(c.x + hashu(c.y))) / 4294967295.0;
    float b = float(hashu(c.x + 1u + hashu(c.y))) / 4294967295.0;
    float d = float(hashu(c.x + hashu(c.y + 1u))) / 4294967295.0;
    float e = float(hashu(c.x + 1u + hashu(c.y + 1u))) / 4294967295.0;
    return mix(mix(a, b, u.x), mix(d, e, u.x), u.y);
}

vec3 environment(vec3 d) {
    float sky = smoothstep(-0.2, 0.8, d.y);
    float window = smoothstep(0.75, 0.95, dot(d, normalize(vec3(0.4, 0.6, 0.8))));
    return mix(vec3(0.06, 0.05, 0.05), vec3(0.55, 0.6, 0.7), sky) + window * vec3(3.0);
}

vec3 irisAlbedo(vec2 q) {
    float r = length(q) / irisRim();
    float a = atan(q.y, q.x);
    float fibres = valueNoise(vec2(a * fibreDetail / 6.2831853, r * 6.0)) * 0.6
                 + valueNoise(vec2(a * fibreDetail / 3.14159, r * 14.0)) * 0.4;
    vec3 col = irisColor * (0.55 + 0.9 * fibres);
    col = mix(col, irisRimColor, smoothstep(0.78, 1.0, r));
    col = mix(col, irisColor * 1.6, smoothstep(pupilRadius + 0.12, pupilRadius, r) * 0.5);
    return r < pupilRadius ? vec3(0.01) : col;
}

void main() {
    vec2 ndc = v_uv * 2.0 - 1.0;
    vec4 vd = u_projectionInverse * vec4(ndc, 1.0, 1.0);
    vec3 rd = normalize((u_viewInverse * vec4(vd.xyz / vd.w, 0.0)).xyz);
    vec3 ro = u_cameraPosition;

    float b = dot(ro, rd);
    float disc = b * b - (dot(ro, ro) - 1.0);
    if (disc < 0.0) {
        fragColor = vec4(environment(rd) * 0.25, 1.0);
        return;
    }
    mat3 toWorld = gazeBasis();
    mat3 toEye = transpose(toWorld);
    vec3 p = toEye * (ro + (-b - sqrt(disc)) * rd);  // hit on the eyeball, eye space
    vec3 dir = toEye * rd;
    vec3 N = normalize(p);
    vec3 V = -dir;
    vec3 L = normalize(toEye * normalize(lightDirection));

    // Iris: refract into the eye and intersect the iris sphere through the limbus ring.
    vec3 T = refract(dir, N, eta);
    // The iris is a sphere cap through the limbus ring whose apex sits irisDome above the ring:
    // centre (0, yc, 0), r2^2 = rim^2 + (threshold - yc)^2.
    float rim = irisRim();
    float dome = max(irisDome, 0.005);  // keeps r2^2 within float precision
    float r2 = (rim * rim + dome * dome) / (2.0 * dome);
    float yc = irisThreshold + dome - r2;
    vec3 c2 = vec3(0.0, yc, 0.0);
    float bb = dot(T, p - c2);
    float cc = dot(p - c2, p - c2) - r2 * r2;
    float hd = bb * bb - cc;
    float t = hd > 0.0 ? -bb - sqrt(hd) : 0.0;
    if (t < 0.0) t = -bb + sqrt(max(hd, 0.0));
    vec3 q = p + t * T;
    vec3 irisN = normalize(q - c2);

    float beta = smoothstep(irisThreshold - limbusWidth, irisThreshold + limbusWidth, N.y);
    float veins = showVeins ? veinAmount * smoothstep(0.55, 0.9, valueNoise(p.xz * 18.0 + p.y * 7.0))
                                        * smoothstep(0.2, 0.75, 1.0 - N.y) : 0.0;
    vec3 sclera = mix(scleraColor, vec3(0.7, 0.12, 0.1), veins);

    // Blend the four lighting parameters across the limbus, then light once.
    vec3 Nd = normalize(mix(N, irisN, beta));
    vec3 kd = mix(sclera, irisAlbedo(q.xz), beta);
    float expo = mix(40.0, specExponent, beta);
    float ks = mix(0.25, specMultiplier, beta);

    float diffuse = max(0.0, (dot(Nd, L) + wrap) / (1.0 + wrap));
    float spec = ks * pow(max(dot(N, normalize(L + V)), 0.0), expo);
    float F = f0 + (1.0 - f0) * pow(1.0 - max(dot(N, V), 0.0), 5.0);
    vec3 refl = F * environment(toWorld * reflect(dir, N));

    vec3 color = kd * (ambient + diffuse * lightColor) + spec * lightColor + refl;
    if (debugView == 1) color = T * 0.5 + 0.5;
    else if (debugView == 2) color = vec3(0.5 + 0.5 * q.xz / rim, 0.0);
    else if (debugView == 3) color = vec3(F);
    else if (debugView == 4) color = vec3(beta);
    fragColor = vec4(color, 1.0);
}
