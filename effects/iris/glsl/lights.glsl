// The talk's lights [TECHNIQUES §3]: ambient + one spot (the only shadow caster) + two points, with
// wrap diffuse and a Blinn-Phong lobe. Shared by the eye and the skin so both are lit alike.
#ifndef IRIS_LIGHTS_GLSL
#define IRIS_LIGHTS_GLSL
#include "spot.glsl"

uniform vec3 ambient = vec3(0.05, 0.05, 0.06);  // @color @group("Lights")
uniform float wrap = 0.2;  // @range(0, 0.5) @group("Lights") @tip("Wrap diffuse (N.L + w) / (1 + w); 0.2 in the talk")
uniform vec3 spotColor = vec3(1.0, 0.96, 0.9);  // @color @group("Spot light")
uniform float spotIntensity = 1.6;  // @range(0, 8) @group("Spot light")
uniform float spotSoftness = 0.3;   // @range(0, 1) @group("Spot light") @tip("Fraction of the cone over which it fades")
uniform vec3 point1Position = vec3(-4.0, 0.8, 3.0);  // @range(-6, 6) @group("Point lights")
uniform vec3 point1Color = vec3(0.30, 0.36, 0.45);   // @color @group("Point lights") @tip("Cool fill")
uniform vec3 point2Position = vec3(1.5, -3.5, 3.0);  // @range(-6, 6) @group("Point lights")
uniform vec3 point2Color = vec3(0.32, 0.22, 0.16);   // @color @group("Point lights") @tip("Warm bounce from below")

// A surface as the talk lights it: the limbus blend has already mixed these four between sclera and
// iris. N shades the diffuse term; the specular lobe sits on the cornea, normal Nc.
struct Surface {
    vec3 N;
    vec3 Nc;
    vec3 kd;
    vec3 ks;
    float expo;
};

float wrapDiffuse(vec3 N, vec3 L) {
    return max(0.0, (dot(N, L) + wrap) / (1.0 + wrap));
}

float blinn(vec3 N, vec3 L, vec3 V, float expo) {
    return pow(max(dot(N, normalize(L + V)), 0.0), expo);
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

// Spot radiance at a world point (cone with a soft edge), and the direction towards the spot.
vec3 spotRadiance(vec3 world, out vec3 L) {
    L = normalize(spotPosition - world);
    float c = dot(-L, normalize(spotTarget - spotPosition));
    float outer = cos(radians(spotAngle));
    float inner = cos(radians(spotAngle * (1.0 - spotSoftness)));
    return spotColor * spotIntensity * smoothstep(outer, inner + 1e-5, c);
}

// Light once. P is the diffuse point (the traced iris hit under the cornea), Pc the cornea point the
// highlight sits on; V the view vector; spot shadows for the diffuse and the specular term.
vec3 lightSurface(Surface s, vec3 P, vec3 Pc, vec3 V, float shadowDiffuse, float shadowSpecular) {
    vec3 L, Lc;
    vec3 spot = spotRadiance(P, L);
    vec3 spotC = spotRadiance(Pc, Lc);
    vec3 c = s.kd * ambient;
    c += spot * s.kd * wrapDiffuse(s.N, L) * shadowDiffuse + spotC * s.ks * blinn(s.Nc, Lc, V, s.expo) * shadowSpecular;
    c += point1Color * (s.kd * wrapDiffuse(s.N, normalize(point1Position - P))
                        + s.ks * blinn(s.Nc, normalize(point1Position - Pc), V, s.expo));
    c += point2Color * (s.kd * wrapDiffuse(s.N, normalize(point2Position - P))
                        + s.ks * blinn(s.Nc, normalize(point2Position - Pc), V, s.expo));
    return c;
}
#endif
