// Morph, then skin, every head vertex: one texel per vertex (TECHNIQUES §8). The outputs are the
// deformed surface the head and the hair passes read: position, normal, tangent (w = handedness).
#include "common/rig.glsl"

uniform float u_time;

uniform float jawOpen = 0.0;    // @range(0, 1) @group("Face") @label("Jaw open (blend shape)")
uniform float cheekPuff = 0.0;  // @range(0, 1) @group("Face") @label("Cheek puff (blend shape)")
uniform float smile = 0.0;      // @range(0, 1) @group("Face") @label("Smile (blend shape)")
uniform float jawAngle = 0.0;   // @range(-5, 25) @group("Bones") @label("Jaw bone (degrees)")
uniform float neckYaw = 0.0;    // @range(-60, 60) @group("Bones") @label("Neck yaw (degrees)")
uniform float neckPitch = 0.0;  // @range(-30, 30) @group("Bones") @label("Neck pitch (degrees)")
uniform float neckRoll = 0.0;   // @range(-30, 30) @group("Bones") @label("Neck roll (degrees)")
uniform vec3 headOffset = vec3(0.0);  // @range(-1, 1) @group("Bones") @label("Head offset")
uniform bool animate = false;   // @group("Animation") @tip("Loop the blend shapes and bones over time")
uniform float animSpeed = 1.0;  // @range(0, 4) @group("Animation") @label("Loop speed")

uniform sampler2D rig;  // @group("Bound textures")

layout(location = 0) out vec4 outPos;
layout(location = 1) out vec4 outNrm;
layout(location = 2) out vec4 outTan;

const vec3 NECK_PIVOT = vec3(0.0, -0.95, -0.05);
const vec3 JAW_HINGE = vec3(0.0, -0.25, -0.05);

vec3 rotX(vec3 p, float deg) { float a = radians(deg), c = cos(a), s = sin(a); return vec3(p.x, c * p.y - s * p.z, s * p.y + c * p.z); }
vec3 rotY(vec3 p, float deg) { float a = radians(deg), c = cos(a), s = sin(a); return vec3(c * p.x + s * p.z, p.y, -s * p.x + c * p.z); }
vec3 rotZ(vec3 p, float deg) { float a = radians(deg), c = cos(a), s = sin(a); return vec3(c * p.x - s * p.y, s * p.x + c * p.y, p.z); }

struct Pose { vec3 w; vec3 neck; float jaw; };

Pose currentPose() {
    Pose p = Pose(vec3(jawOpen, cheekPuff, smile), vec3(neckYaw, neckPitch, neckRoll), jawAngle);
    if (animate) {
        float t = u_time * animSpeed;
        p.w = clamp(p.w + vec3(0.5 + 0.5 * sin(t * 1.7), 0.5 + 0.5 * sin(t * 1.1 + 1.0), 0.5 + 0.5 * sin(t * 0.7 + 2.0)), 0.0, 1.0);
        p.neck += vec3(25.0 * sin(t * 0.5), 8.0 * sin(t * 0.8), 6.0 * sin(t * 0.6));
        p.jaw += 10.0 * (0.5 + 0.5 * sin(t * 1.7));
    }
    return p;
}

vec3 neckDir(vec3 d, Pose p) { return rotY(rotX(rotZ(d, p.neck.z), p.neck.y), p.neck.x); }
vec3 jawDir(vec3 d, Pose p) { return neckDir(rotX(d, p.jaw), p); }
vec3 neckPoint(vec3 x, Pose p) { return headOffset + NECK_PIVOT + neckDir(x - NECK_PIVOT, p); }
vec3 jawPoint(vec3 x, Pose p) { return neckPoint(JAW_HINGE + rotX(x - JAW_HINGE, p.jaw), p); }

void main() {
    int vid = int(gl_FragCoord.y) * RIG_WIDTH + int(gl_FragCoord.x);
    Pose pose = currentPose();
    vec4 p0 = rigFetch(rig, 0, vid);
    vec3 p = p0.xyz, n = rigFetch(rig, 1, vid).xyz;
    vec4 t0 = rigFetch(rig, 2, vid);
    vec3 t = t0.xyz;
    for (int k = 0; k < 3; ++k) {  // morph first ...
        p += pose.w[k] * rigFetch(rig, 3 + 3 * k, vid).xyz;
        n += pose.w[k] * rigFetch(rig, 4 + 3 * k, vid).xyz;
        t += pose.w[k] * rigFetch(rig, 5 + 3 * k, vid).xyz;
    }
    n = normalize(n);
    float s = p0.w;  // ... then skin: jaw weight s, neck 1 - s
    vec3 ps = mix(neckPoint(p, pose), jawPoint(p, pose), s);
    vec3 ns = normalize(mix(neckDir(n, pose), jawDir(n, pose), s));
    vec3 ts = mix(neckDir(t, pose), jawDir(t, pose), s);
    ts = normalize(ts - ns * dot(ts, ns));
    outPos = vec4(ps, 1.0);
    outNrm = vec4(ns, 0.0);
    outTan = vec4(ts, t0.w);
}
