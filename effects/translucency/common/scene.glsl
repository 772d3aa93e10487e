// Scene, camera and light shared by every pass of the translucency effect.
//
// Presets hold parameter values only, so the scene switch lives here: with `oracleSphere` on,
// every pass uses a fixed orthographic camera on +Z looking down -z whose view spans exactly
// [-1.25, 1.25] in x and y (widened on the long side of a non-square target), and the effect's
// meshes swap the hand for a unit sphere (effect.yaml: mesh `enabled_by`). Off, the effect's
// orbit camera feeds the usual built-ins.
#pragma once

uniform mat4 u_view;
uniform mat4 u_viewProjection;
uniform vec3 u_cameraPosition;
uniform vec2 u_resolution;

/// @group("Scene") @label("Oracle scene (unit sphere, orthographic)")
/// @tip("Replaces the hand with a unit sphere at the origin under an orthographic camera looking down -z over [-1.25, 1.25]; its thickness is 2 sqrt(1 - r^2)")
uniform bool oracleSphere = false;

/// @group("Light") @range(-6, 6) @label("Light position")
/// @tip("The bright light behind the hand; the camera looks towards it")
uniform vec3 lightPosition = vec3(0.1, 0.5, -2.6);
/// @group("Light") @label("Light pillar") @tip("A vertical column of light through the light position; L is taken from the nearest point of the column (the talk's pillar of light)")
uniform bool lightPillar = false;
uniform vec3 lightColor = vec3(1.0, 0.93, 0.82);  // @color @group("Light")
uniform float lightIntensity = 3.0;  // @range(0, 10) @group("Light")

const float ORACLE_HALF_EXTENT = 1.25;
const float ORACLE_EYE_Z = 5.0;
const float ORACLE_NEAR = 0.1;
const float ORACLE_FAR = 10.0;

vec2 oracleHalfExtent() {
    float aspect = u_resolution.x / max(u_resolution.y, 1.0);
    return ORACLE_HALF_EXTENT * vec2(max(aspect, 1.0), max(1.0 / aspect, 1.0));
}

mat4 sceneView() {
    if (!oracleSphere) return u_view;
    mat4 v = mat4(1.0);
    v[3] = vec4(0.0, 0.0, -ORACLE_EYE_Z, 1.0);  // eye at (0, 0, 5), looking down -z, +y up
    return v;
}

mat4 sceneViewProjection() {
    if (!oracleSphere) return u_viewProjection;
    vec2 h = oracleHalfExtent();
    mat4 p = mat4(1.0);  // glOrtho(-h.x, h.x, -h.y, h.y, near, far); columns are GLSL's first index
    p[0][0] = 1.0 / h.x;
    p[1][1] = 1.0 / h.y;
    p[2][2] = -2.0 / (ORACLE_FAR - ORACLE_NEAR);
    p[3][2] = -(ORACLE_FAR + ORACLE_NEAR) / (ORACLE_FAR - ORACLE_NEAR);
    return p * sceneView();
}

// Distance travelled from the eye along the view ray to p, in world units. Differences of it
// between the surfaces a ray crosses are chord lengths, under either camera.
float rayDistance(vec3 p) {
    return oracleSphere ? ORACLE_EYE_Z - p.z : distance(p, u_cameraPosition);
}

// V of the talk: from the fragment towards the camera.
vec3 toCamera(vec3 p) {
    return oracleSphere ? vec3(0.0, 0.0, 1.0) : normalize(u_cameraPosition - p);
}

// The world-space view ray through a point of the target given in NDC (x, y in [-1, 1]).
// The view ray through ndc as two homogeneous points, on the near and the far plane. Both are
// linear in ndc, so a vertex shader can compute them at the corners and let the rasteriser
// interpolate them (noperspective) instead of inverting the matrix for every pixel.
void sceneRayPoints(vec2 ndc, out vec4 nearH, out vec4 farH) {
    if (oracleSphere) {
        nearH = vec4(ndc * oracleHalfExtent(), ORACLE_EYE_Z, 1.0);
        farH = nearH - vec4(0.0, 0.0, 1.0, 0.0);
        return;
    }
    mat4 inv = inverse(u_viewProjection);
    nearH = inv * vec4(ndc, -1.0, 1.0);
    farH = inv * vec4(ndc, 1.0, 1.0);
}

void sceneRay(vec2 ndc, out vec3 origin, out vec3 dir) {
    vec4 nearH, farH;
    sceneRayPoints(ndc, nearH, farH);
    origin = nearH.xyz / nearH.w;
    dir = normalize(farH.xyz / farH.w - origin);
}

// The point the light arrives from: the light itself, or the nearest point of the pillar.
vec3 lightPoint(vec3 p) {
    return lightPillar ? vec3(lightPosition.x, p.y, lightPosition.z) : lightPosition;
}

// L of the talk: from the light towards the fragment.
vec3 fromLight(vec3 p) {
    return normalize(p - lightPoint(p));
}
