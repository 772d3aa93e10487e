// The key light and Kajiya-Kay hair shading (TECHNIQUES §8), shared by the head and hair passes.
uniform vec3 lightDir = vec3(0.45, 0.65, 0.6);  // @group("Light") @label("Light direction")
uniform vec3 lightColor = vec3(1.0, 0.97, 0.92); // @color @group("Light")
uniform float ambient = 0.25;                    // @range(0, 1) @group("Light")

// Kajiya-Kay: diffuse Kd sqrt(1 - (T.L)^2); specular Ks max(0, sqrt(1 - (T.L)^2) sqrt(1 - (T.V)^2) - (T.L)(T.V))^p.
// Returns (diffuse, specular) for unit T, L, V.
vec2 kajiyaKay(vec3 T, vec3 L, vec3 V, float Kd, float Ks, float p) {
    float tl = dot(T, L), tv = dot(T, V);
    float sl = sqrt(max(0.0, 1.0 - tl * tl)), sv = sqrt(max(0.0, 1.0 - tv * tv));
    return vec2(Kd * sl, Ks * pow(max(0.0, sl * sv - tl * tv), p));
}

// Light reaching a world point through the hair: exp(-kappa Omega) from the opacity shadow map,
// looked up a little toward the light so a hair does not shadow itself.
uniform float shadowDensity = 0.5;  // @range(0, 4) @group("Shadow") @label("Kappa (0: no hair shadows)")
uniform float shadowBias = 0.03;    // @range(0, 0.2) @group("Shadow")
