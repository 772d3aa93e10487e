// Lookdev ball: a sphere ray-traced per pixel, lit by a key light, on a shader-ball stage
// (ground with contact shadows, 18% grey and chrome reference spheres, a 24-patch colour chart).
#include "common/lighting.glsl"
#include "common/lighting.glsl"   // twice on purpose: the include guard keeps it single
#include "common/stage.glsl"

in vec2 v_uv;
out vec4 fragColor;

uniform mat4 u_viewInverse;
uniform mat4 u_projectionInverse;
uniform vec3 u_cameraPosition;
uniform float u_time;

/// @group("Surface") @label("Base colour") @tip("Diffuse albedo of the ball")
uniform vec3 baseColor = vec3(0.80, 0.32, 0.18);  // @color
uniform sampler2D albedoMap;  // @texture("textures/checker.png") @group("Surface") @label("Albedo map")
uniform float mapAmount = 0.35;  // @range(0, 1) @group("Surface") @tip("How much of the albedo map shows")
uniform float mapScale = 4.0;    // @range(1, 16) @step(1) @group("Surface")

/// @group("Specular") @range(2, 4000) @log @label("Exponent")
uniform float specExponent = 64.0;
uniform float specStrength = 0.6;  // @range(0, 2) @group("Specular")
uniform vec3 specColor = vec3(1.0, 0.95, 0.9);  // @color @group("Specular")
/// @group("Specular") @range(0, 4) @label("Specular antialiasing")
/// @tip("Widens the highlight by the normal's variation within the pixel (0: off)")
uniform float specularAA = 1.0;

/// @group("Rim") @tip("Suit layer 3 falloff: bias + scale * (1 - N.V)^power")
uniform float rimBias = 0.05;   // @range(0, 1) @group("Rim")
uniform float rimScale = 1.0;   // @range(0, 2) @group("Rim")
uniform float rimPower = 5.0;   // @range(1, 8) @group("Rim")
uniform vec3 rimColor = vec3(0.55, 0.7, 1.0);  // @color @group("Rim")

/// @group("Lights") @label("Key direction") @range(-1, 1) @tip("Towards the key light")
uniform vec3 keyDirection = vec3(-0.5, 0.7, 0.6);
uniform vec3 keyColor = vec3(1.0, 0.96, 0.9);  // @color @group("Lights")
uniform float keyIntensity = 1.2;  // @range(0, 4) @group("Lights")
uniform float wrap = 0.2;          // @range(0, 0.6) @step(0.01) @group("Lights") @tip("Wrap lighting amount")
uniform bool spin = false;         // @group("Lights") @label("Orbit the key light")

/// @enum(Lit, Normals, Diffuse, Specular, Rim, Albedo) @group("Debug") @label("View")
uniform int viewMode = 0;
uniform vec3 backgroundTop = vec3(0.30, 0.33, 0.38);     // @color @group("Background")
uniform vec3 backgroundBottom = vec3(0.08, 0.08, 0.09);  // @color @group("Background")
uniform float ballRadius = 1.0;  // @hidden

vec3 background(vec3 dir) {
    return mix(backgroundBottom, backgroundTop, smoothstep(-0.3, 0.6, dir.y));
}

/// @group("Stage") @tip("Ground, contact shadows, reference spheres and chart; off = the ball on a gradient")
uniform bool stage = true;
uniform bool showGrey = true;    // @group("Stage") @label("Grey sphere") @tip("18% grey Lambert reference")
uniform bool showChrome = true;  // @group("Stage") @label("Chrome sphere") @tip("Mirror reference of the lighting")
uniform bool showChart = true;   // @group("Stage") @label("Colour chart") @tip("ColorChecker classic, sRGB values made linear")
uniform vec3 groundColor = vec3(0.18, 0.18, 0.18);  // @color @group("Stage") @tip("Ground albedo (linear)")
uniform vec3 ambientColor = vec3(0.30, 0.33, 0.38);  // @color @group("Stage") @tip("Uniform sky light on the stage objects")
uniform float ambientIntensity = 1.0;  // @range(0, 2) @group("Stage")
uniform float shadowSoftness = 0.08;   // @range(0.01, 0.5) @group("Stage") @tip("Penumbra of the key light's sphere shadows")

// Material ball and key light shared by the plain view and the stage.
vec3 keyDir() {
    vec3 L = normalize(keyDirection);
    if (spin) {
        float a = u_time;
        L = normalize(vec3(cos(a) * L.x - sin(a) * L.z, L.y, sin(a) * L.x + cos(a) * L.z));
    }
    return L;
}

// The material ball's shading at P with normal N; `terms` gets diffuse, specular, rim, albedo for the debug views.
vec3 shadeBall(vec3 P, vec3 N, vec3 dir, vec3 L, float shadow, out vec3 diffuse, out vec3 specular, out float rim, out vec3 albedo) {
    vec3 V = -dir;
    vec2 uv = vec2(atan(N.z, N.x) / 6.2831853 + 0.5, acos(clamp(N.y, -1.0, 1.0)) / 3.1415927);
    albedo = mix(baseColor, baseColor * texture(albedoMap, uv * mapScale).rgb, mapAmount);
    vec3 light = keyColor * keyIntensity;
    diffuse = albedo * wrapDiffuse(N, L, wrap) * light * shadow;
    vec2 lobe = antialiasedLobe(N, specExponent, specularAA);  // the highlight widened by N's variation in the pixel
    specular = specColor * specStrength * lobe.y * blinnPhong(N, L, V, lobe.x) * light * shadow;
    rim = rimFalloff(N, V, rimBias, rimScale, rimPower);
    return mix(diffuse + specular, rimColor * background(reflect(dir, N)) * 2.0, rim);
}

vec3 debugView(vec3 lit, vec3 N, vec3 diffuse, vec3 specular, float rim, vec3 albedo) {
    if (viewMode == 1) return N * 0.5 + 0.5;
    if (viewMode == 2) return diffuse;
    if (viewMode == 3) return specular;
    if (viewMode == 4) return vec3(rim);
    if (viewMode == 5) return albedo;
    return lit;
}

// The colour seen along the ray from ro in direction dir.
vec3 shade(vec3 ro, vec3 dir) {
    vec3 L = keyDir();
    vec3 light = keyColor * keyIntensity;
    vec3 ball = vec3(0.0);
    vec3 grey = ballRadius * vec3(1.52, GREY_RADIUS - 1.0, 0.18);
    vec3 chrome = ballRadius * vec3(1.73, CHROME_RADIUS - 1.0, -1.14);
    float rg = ballRadius * GREY_RADIUS;
    float rc = ballRadius * CHROME_RADIUS;
    float groundY = -ballRadius;

    float t = sphereHit(ro, dir, ball, ballRadius);
    int hit = t > 0.0 ? HIT_BALL : HIT_NONE;
    if (!stage) {
        if (hit == HIT_NONE) return background(dir);
        vec3 P = ro + t * dir;
        vec3 N = normalize(P);
        vec3 diffuse; vec3 specular; float rim; vec3 albedo;
        vec3 lit = shadeBall(P, N, dir, L, 1.0, diffuse, specular, rim, albedo);
        return debugView(lit, N, diffuse, specular, rim, albedo);
    }

    float tg = showGrey ? sphereHit(ro, dir, grey, rg) : -1.0;
    if (tg > 0.0 && (hit == HIT_NONE || tg < t)) { t = tg; hit = HIT_GREY; }
    float tc = showChrome ? sphereHit(ro, dir, chrome, rc) : -1.0;
    if (tc > 0.0 && (hit == HIT_NONE || tc < t)) { t = tc; hit = HIT_CHROME; }
    vec2 chartUv = vec2(-1.0);
    float tq = showChart ? chartHit(ro, dir, groundY, ballRadius, chartUv) : -1.0;
    if (tq > 0.0 && (hit == HIT_NONE || tq < t)) { t = tq; hit = HIT_CHART; }
    float tp = dir.y < 0.0 ? (groundY - ro.y) / dir.y : -1.0;
    if (tp > 0.0 && (hit == HIT_NONE || tp < t)) { t = tp; hit = HIT_GROUND; }
    if (hit == HIT_NONE) return background(dir);

    vec3 P = ro + t * dir;
    vec3 N = vec3(0.0, 1.0, 0.0);
    vec3 diffuse = vec3(0.0); vec3 specular = vec3(0.0); float rim = 0.0; vec3 albedo = vec3(0.0);
    vec3 lit;
    // the key light's soft shadow from each sphere, and their occlusion of the sky light
    float shadow = 1.0;
    float ao = 1.0;
    if (hit == HIT_BALL) N = normalize(P - ball);
    else if (hit == HIT_GREY) N = normalize(P - grey);
    else if (hit == HIT_CHROME) N = normalize(P - chrome);
    else if (hit == HIT_CHART) N = chartNormal();
    vec3 Po = P + N * 1e-3;
    if (hit != HIT_BALL) { shadow *= sphereSoftShadow(Po, L, ball, ballRadius, shadowSoftness); ao *= 1.0 - sphereOcclusion(Po, N, ball, ballRadius); }
    if (hit != HIT_GREY && showGrey) { shadow *= sphereSoftShadow(Po, L, grey, rg, shadowSoftness); ao *= 1.0 - sphereOcclusion(Po, N, grey, rg); }
    if (hit != HIT_CHROME && showChrome) { shadow *= sphereSoftShadow(Po, L, chrome, rc, shadowSoftness); ao *= 1.0 - sphereOcclusion(Po, N, chrome, rc); }
    vec3 ambient = ambientColor * ambientIntensity * ao;

    if (hit == HIT_BALL) {
        lit = shadeBall(P, N, dir, L, shadow, diffuse, specular, rim, albedo) + albedo * ambient;
    } else if (hit == HIT_CHROME) {
        // a mirror: the environment in the reflected direction, the key light's highlight, chrome's F0 tint
        vec3 R = reflect(dir, N);
        albedo = vec3(CHROME_F0);
        vec3 Rg = R.y < 0.0 ? groundColor * (ambientColor * ambientIntensity) : background(R);
        specular = albedo * (Rg + light * shadow * pow(max(dot(R, L), 0.0), 2000.0) * 20.0);
        lit = specular;
    } else {
        // Lambert: albedo * max(N.L, 0) * light, with no 1/pi (the shader's convention, as the ball's diffuse)
        if (hit == HIT_GREY) albedo = vec3(GREY_ALBEDO);
        else if (hit == HIT_CHART) albedo = chartAlbedo(chartUv);
        else albedo = groundColor;
        diffuse = albedo * max(dot(N, L), 0.0) * light * shadow;
        lit = diffuse + albedo * ambient;
        if (hit == HIT_GROUND) {
            // the ground fades into the gradient far away, so the stage has no hard horizon
            float fade = smoothstep(6.0, 14.0, length(P.xz)) ;
            lit = mix(lit, background(dir), fade);
        }
    }
    return debugView(lit, N, diffuse, specular, rim, albedo);
}

void main() {
    vec2 ndc = v_uv * 2.0 - 1.0;
    vec4 viewDir = u_projectionInverse * vec4(ndc, 1.0, 1.0);
    vec3 dir = normalize((u_viewInverse * vec4(viewDir.xyz / viewDir.w, 0.0)).xyz);
    vec3 color = shade(u_cameraPosition, dir);
    fragColor = vec4(color, 1.0);
}
