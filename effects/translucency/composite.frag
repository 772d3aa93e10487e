// Final composite: the bright light seen behind the subject, the shaded surface over it and a
// soft tone curve (colours are display values, as in the talk's demo). Debug views show one buffer or term instead.
#include "common/scene.glsl"
#include "common/look.glsl"
#include "common/skin.glsl"

in vec2 v_uv;
noperspective in vec4 v_rayNear;  // the view ray's near and far points (composite.vert)
noperspective in vec4 v_rayFar;
out vec4 fragColor;

uniform sampler2D shaded;        // rgb: linear colour; a: distance from the eye to the surface, 0 = none
uniform sampler2D thicknessMap;  // raw thickness map (R body, G bones)
uniform sampler2D blurred;       // the same after the 11x11 blur

uniform vec3 backgroundColor = vec3(0.015, 0.014, 0.02);  // @color @group("Output") @label("Background")
uniform float glowRadius = 0.5;  // @range(0.02, 2) @group("Light") @label("Glow radius") @tip("Size of the light's visible glow, in world units")
uniform float glowStrength = 3.0;  // @range(0, 20) @group("Light") @label("Glow strength")
uniform float exposure = 1.0;  // @range(0.1, 8) @log @group("Output")

// Closest approach of the view ray to the light (point or pillar) and how far along the ray it is.
vec2 rayToLight(vec3 o, vec3 d) {
    if (lightPillar) {
        vec2 dxz = d.xz;
        float len2 = max(dot(dxz, dxz), 1e-8);
        vec2 w = lightPosition.xz - o.xz;
        float s = dot(w, dxz) / len2;
        vec3 hit = o + s * d;
        return vec2(length(hit.xz - lightPosition.xz), s);
    }
    vec3 w = lightPosition - o;
    float s = dot(w, d);
    return vec2(length(w - s * d), s);
}

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 surf = texelFetch(shaded, px, 0);
    vec3 o = v_rayNear.xyz / v_rayNear.w;
    vec3 d = normalize(v_rayFar.xyz / v_rayFar.w - o);
    vec2 hit = rayToLight(o, d);
    float r = hit.x / glowRadius;  // squared by a product: pow(r, 2.0) costs llvmpipe a log and an exp
    float glow = exp(-r * r) + 0.015 * exp(-0.5 * r);
    vec3 light = hit.y > 0.0 ? glowStrength * glow * lightColor * lightIntensity : vec3(0.0);
    bool covered = surf.a > 0.0;
    vec3 colour = covered ? surf.rgb : backgroundColor;
    if (!covered || hit.y < surf.a) colour += light;  // the light's glow unless the surface hides it
    vec3 shown = 1.0 - exp(-colour * exposure);  // colours are authored as display values
    // Debug views, chosen at the end without branching: llvmpipe runs every side of a branch for
    // every pixel, and early returns cost it more than the few selects below.
    // The maps are half the output size: read them filtered at this pixel's place. Both fetches
    // run in every view, so one whose map is not shown reads a fixed texel, which stays cached.
    // At an explicit level 0 (the maps have no mipmaps, so the same texels): llvmpipe then skips
    // the level-of-detail work of an implicit-derivative fetch, about 2.5 ms a 720p frame.
    bool rawView = debugView == VIEW_THICKNESS;
    bool blurView = debugView == VIEW_BLURRED || debugView == VIEW_BONES;
    bool mapView = rawView || blurView;
    vec2 raw = textureLod(thicknessMap, rawView ? v_uv : vec2(0.5), 0.0).rg;
    vec2 blur = textureLod(blurred, blurView ? v_uv : vec2(0.5), 0.0).rg;
    vec2 tb = rawView ? raw : blur;
    float v = debugView == VIEW_BONES ? saturate(tb.g / boneMax) : normalisedThickness(tb.r, thicknessMin, thicknessMax);
    shown = mapView ? vec3(v) : (debugView != VIEW_FINAL ? clamp(surf.rgb, 0.0, 1.0) : shown);
    fragColor = vec4(shown, 1.0);
}
