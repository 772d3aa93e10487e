// Hero suit (TECHNIQUES §4, the talk's "beautiful hero suit"): three lighting layers composited
// in one fragment shader, every constant a named uniform so the look can be found with sliders.
//   Layer 1: diffuse + a broad, faint, noisy Blinn-Phong specular from three lights (fixed exponent),
//            modulated by amount and colour maps, bump-mapped, with high-frequency specular noise.
//   Layer 2: a sharp metal from three more Blinn-Phong lights, no diffuse, composited after layer 1
//            by a ratio (with a smoother normal, so it reads as lying under layer 1).
//   Layer 3: a reflection of the static cube, its transparency a tuned dot(N, V) falloff.
//   Then ordinary lighting and the output curve.
#include "common/suit_env.glsl"
#include "common/suit_lighting.glsl"

in vec3 v_worldPos;
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv;
out vec4 fragColor;

uniform vec3 u_cameraPosition;

// ---- the eight textures (bound in effect.yaml) --------------------------------------------------
uniform sampler2D colorMap;        // @group("Layer 1") @label("Colour map")
uniform sampler2D specAmountMap;   // @group("Layer 1") @label("Specular amount map")
uniform sampler2D specColorMap;    // @group("Layer 1") @label("Specular colour map")
uniform sampler2D normalMap;       // @group("Layer 1") @label("Normal map")
uniform sampler2D specNoiseMap;    // @group("Layer 1") @label("Specular noise map")
uniform sampler2D ratioMap;        // @group("Layer 2") @label("Layer 2 ratio mask")
uniform sampler2D reflectMaskMap;  // @group("Layer 3") @label("Reflection mask")

// ---- layer 1 -------------------------------------------------------------------------------
/// @group("Layer 1") @order(1) @range(0.5, 8) @tip("Tiling of every map over the mesh's uv")
uniform float textureScale = 2.0;
uniform vec3 baseColor = vec3(0.12, 0.17, 0.36);  // @color @group("Layer 1") @label("Diffuse colour")
uniform float diffuseAmount = 0.9;   // @group("Layer 1") @range(0, 2)
uniform vec3 ambientColor = vec3(0.05, 0.055, 0.065);  // @color @group("Layer 1") @tip("Diffuse fill where no light reaches")
uniform float bumpStrength = 1.0;    // @group("Layer 1") @range(0, 3) @tip("Slope scale of the normal map")
uniform float spec1Strength = 0.5;   // @group("Layer 1") @range(0, 2) @label("Sheen strength")
/// @group("Layer 1") @range(2, 64) @label("Sheen exponent") @tip("Fixed Blinn-Phong exponent of layer 1: broad")
uniform float spec1Exponent = 16.0;
uniform float noiseAmount = 0.8;     // @group("Layer 1") @range(0, 2) @tip("k_noise: 1 + k (noise - 0.5)")
/// @group("Layer 1") @range(8, 64) @tip("High-frequency specular noise: repeats per texture tile")
uniform float noiseFrequency = 16.0;

// ---- layer 2 -------------------------------------------------------------------------------
uniform vec3 metalColor = vec3(0.85, 0.88, 0.95);  // @color @group("Layer 2") @order(2)
uniform float spec2Strength = 3.0;   // @group("Layer 2") @range(0, 4) @label("Metal strength")
/// @group("Layer 2") @range(32, 1024) @log @label("Metal exponent") @tip("Fixed Blinn-Phong exponent of layer 2: sharp")
uniform float spec2Exponent = 160.0;
/// @group("Layer 2") @range(0, 1) @label("Layer 1/2 ratio") @tip("mix(layer 1, layer 2, ratio * mask); 0 shows layer 1 alone")
uniform float layerRatio = 0.8;
uniform float layer2Bump = 0.3;      // @group("Layer 2") @range(0, 3) @tip("Bump seen through the top coat")

// ---- layer 3 -------------------------------------------------------------------------------
uniform vec3 reflectColor = vec3(0.8, 0.85, 0.95);  // @color @group("Layer 3") @order(3) @label("Reflection colour")
uniform float reflectBias = 0.15;    // @group("Layer 3") @range(0, 1) @tip("Reflection weight facing the camera (N.V = 1)")
uniform float reflectScale = 0.9;    // @group("Layer 3") @range(0, 2)
uniform float reflectPower = 3.0;    // @group("Layer 3") @range(1, 8) @tip("Falloff towards the rim")
uniform float reflectBlur = 0.0;     // @group("Layer 3") @range(0, 7) @tip("Mip level of the cube lookup: rougher metal")
uniform float maskStrength = 1.0;    // @group("Layer 3") @range(0, 1) @tip("How much the reflection mask removes")
/// @group("Layer 3") @enum(Tuned, "Plain N.V") @label("Falloff")
/// @tip("The talk's comparison: plain dot(N, V) is too strong over the whole surface")
uniform int falloffMode = 0;

// ---- lights: three for layer 1, three more for layer 2 (directions point towards the light) ---
uniform vec3 light1Dir = vec3(0.8, 0.6, 0.9);     // @group("Lights") @order(4) @range(-1, 1) @label("Light 1 direction (layer 1)")
uniform vec3 light1Color = vec3(1.0, 0.96, 0.9);  // @color @group("Lights")
uniform float light1Power = 1.1;                  // @group("Lights") @range(0, 4)
uniform vec3 light2Dir = vec3(-1.0, 0.3, 0.6);    // @group("Lights") @range(-1, 1) @label("Light 2 direction (layer 1)")
uniform vec3 light2Color = vec3(0.8, 0.88, 1.0);  // @color @group("Lights")
uniform float light2Power = 0.45;                 // @group("Lights") @range(0, 4)
uniform vec3 light3Dir = vec3(0.1, 0.4, -1.0);    // @group("Lights") @range(-1, 1) @label("Light 3 direction (layer 1)")
uniform vec3 light3Color = vec3(1.0, 1.0, 1.0);   // @color @group("Lights")
uniform float light3Power = 0.8;                  // @group("Lights") @range(0, 4)
uniform vec3 light4Dir = vec3(0.5, 0.9, 0.7);     // @group("Lights") @range(-1, 1) @label("Light 4 direction (layer 2)")
uniform vec3 light4Color = vec3(1.0, 0.97, 0.92); // @color @group("Lights")
uniform float light4Power = 1.0;                  // @group("Lights") @range(0, 4)
uniform vec3 light5Dir = vec3(-0.7, 0.5, 0.8);    // @group("Lights") @range(-1, 1) @label("Light 5 direction (layer 2)")
uniform vec3 light5Color = vec3(0.85, 0.9, 1.0);  // @color @group("Lights")
uniform float light5Power = 0.7;                  // @group("Lights") @range(0, 4)
uniform vec3 light6Dir = vec3(-0.3, 0.8, -0.9);   // @group("Lights") @range(-1, 1) @label("Light 6 direction (layer 2)")
uniform vec3 light6Color = vec3(1.0, 1.0, 1.0);   // @color @group("Lights")
uniform float light6Power = 0.8;                  // @group("Lights") @range(0, 4)
/// @group("Lights") @range(0, 1) @tip("Ordinary lighting after the layers: light 1 shading the composite")
uniform float lightingAmount = 0.35;
uniform float lightWrap = 0.5;       // @group("Lights") @range(0, 1) @tip("Wrap of that final shading")

/// @group("View") @enum(Final, "Layer 1", "Layer 2", "Layers 1+2", "Layer 3 weight", Reflection, Normal)
/// @label("Show") @tip("Debug views are raw linear values (no exposure, no curve)")
uniform int viewMode = 0;

/// @group("View") @range(0, 4) @label("Specular antialiasing")
/// @tip("Widens each highlight by the normal's variation within the pixel (0: off); keeps bumpy metal from sparkling")
uniform float specularAA = 1.0;

vec3 layer1Light(vec3 N, vec3 V, vec3 L, vec3 C, vec3 albedo, vec3 sheen, vec2 lobe) {
    return C * (diffuseAmount * albedo * max(dot(N, L), 0.0) + sheen * lobe.y * blinnPhong(N, L, V, lobe.x));
}

void main() {
    vec2 uv = v_uv * textureScale;
    vec3 Ng = normalize(v_normal);
    vec3 tn = texture(normalMap, uv).xyz * 2.0 - 1.0;
    vec3 N1 = bumpedNormal(Ng, v_tangent, tn, bumpStrength);
    vec3 N2 = bumpedNormal(Ng, v_tangent, tn, layer2Bump);
    vec3 V = normalize(u_cameraPosition - v_worldPos);
    vec3 L1 = normalize(light1Dir), L2 = normalize(light2Dir), L3 = normalize(light3Dir);
    vec3 L4 = normalize(light4Dir), L5 = normalize(light5Dir), L6 = normalize(light6Dir);

    // Layer 1: Σ C_i [Kd albedo max(N.L, 0) + amount specCol (1 + k (noise - 0.5)) BP(n1)] + ambient
    vec3 albedo = baseColor * texture(colorMap, uv).rgb;
    float amount = texture(specAmountMap, uv).r;
    vec3 specCol = texture(specColorMap, uv).rgb;
    float noise = texture(specNoiseMap, uv * noiseFrequency).r;
    vec3 sheen = spec1Strength * amount * specCol * (1.0 + noiseAmount * (noise - 0.5));
    vec2 lobe1 = antialiasedLobe(N1, spec1Exponent, specularAA);  // (exponent, energy factor) for this pixel
    vec3 layer1 = ambientColor * albedo
        + layer1Light(N1, V, L1, light1Color * light1Power, albedo, sheen, lobe1)
        + layer1Light(N1, V, L2, light2Color * light2Power, albedo, sheen, lobe1)
        + layer1Light(N1, V, L3, light3Color * light3Power, albedo, sheen, lobe1);

    // Layer 2: Σ C_j metalColor BP(n2), no diffuse
    vec2 lobe2 = antialiasedLobe(N2, spec2Exponent, specularAA);
    vec3 layer2 = spec2Strength * metalColor * lobe2.y * (
          light4Color * light4Power * blinnPhong(N2, L4, V, lobe2.x)
        + light5Color * light5Power * blinnPhong(N2, L5, V, lobe2.x)
        + light6Color * light6Power * blinnPhong(N2, L6, V, lobe2.x));

    // Composited after layer 1, so it only shows where the ratio lets it: ratio 0 is layer 1 alone.
    float ratio = layerRatio * texture(ratioMap, uv).r;
    vec3 c12 = mix(layer1, layer2, ratio);

    // Layer 3: cube reflection along the true reflection vector, weighted by the tuned falloff.
    float alpha = falloffMode == 1 ? clamp(dot(N1, V), 0.0, 1.0)
                                   : reflectionWeight(N1, V, reflectBias, reflectScale, reflectPower);
    vec3 R = reflect(-V, N1);
    vec3 env = textureLod(envMap, R, reflectBlur).rgb * envExposure * reflectColor;
    float mask = mix(1.0, texture(reflectMaskMap, uv).r, maskStrength);
    vec3 c123 = mix(c12, env, alpha * mask);

    // Then ordinary lighting: light 1 shades the composite a little, grounding the figure.
    vec3 color = c123 * mix(1.0, wrappedDiffuse(N1, L1, lightWrap), lightingAmount);

    if (viewMode == 1) color = layer1;
    else if (viewMode == 2) color = layer2;
    else if (viewMode == 3) color = c12;
    else if (viewMode == 4) color = vec3(alpha);
    else if (viewMode == 5) color = env;
    else if (viewMode == 6) color = N1 * 0.5 + 0.5;
    else color = filmic(color * exposure);
    fragColor = vec4(color, 1.0);
}
