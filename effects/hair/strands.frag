// Every point of every strand, one texel each (x: point along the strand, y: strand row): guides
// rebuilt from their surface-space offsets on the deformed head, p = root + TBN_now * o, and
// interpolated hairs from their guide's offsets at their own root, pulled toward the guide by
// the clump map. w = 1 for a hair that shows, 0 for a hidden one (density, cut: still computed),
// -1 for an unused row.
#include "common/rig.glsl"

uniform sampler2D strandData;  // @group("Bound textures")
uniform sampler2D skinPos;  // @group("Bound textures")
uniform sampler2D skinNrm;  // @group("Bound textures")
uniform sampler2D skinTan;  // @group("Bound textures")
uniform sampler2D densityMap;  // @group("Bound textures")
uniform sampler2D clumpMap;  // @group("Bound textures")
uniform sampler2D cutMap;  // @group("Bound textures")
uniform sampler2D lengthMap;  // @group("Bound textures")

uniform float densityScale = 2400.0;  // @range(0, 4000) @group("Scalp") @label("Density (hairs per unit area at 1)")
uniform float lengthScale = 1.0;      // @range(0, 1) @group("Scalp") @label("Length")
uniform float clumping = 1.0;         // @range(0, 1) @group("Scalp") @label("Clumping")
uniform bool showGuides = true;       // @group("Scalp") @label("Draw guide hairs")
uniform bool showInterpolated = true; // @group("Scalp") @label("Draw interpolated hairs")

out vec4 fragColor;

#define HEADER 4

vec3 offsetAt(int row, float x, int points) {
    float c = clamp(x, 0.0, float(points - 1));
    int i0 = int(floor(c));
    int i1 = min(i0 + 1, points - 1);
    vec3 a = texelFetch(strandData, ivec2(HEADER + i0, row), 0).xyz;
    vec3 b = texelFetch(strandData, ivec2(HEADER + i1, row), 0).xyz;
    return mix(a, b, c - float(i0));
}

void rowFrame(int row, out vec3 root, out mat3 tbn) {
    vec4 h0 = texelFetch(strandData, ivec2(0, row), 0);
    vec4 h1 = texelFetch(strandData, ivec2(1, row), 0);
    surfaceFrame(skinPos, skinNrm, skinTan, ivec3(h0.xyz + 0.5), h1.xyz, root, tbn);
}

void main() {
    int i = int(gl_FragCoord.x), row = int(gl_FragCoord.y);
    int points = textureSize(strandData, 0).x - HEADER;
    vec4 h0 = texelFetch(strandData, ivec2(0, row), 0);
    if (h0.w < -0.5) { fragColor = vec4(0.0, 0.0, 0.0, -1.0); return; }  // an unused row
    vec4 h1 = texelFetch(strandData, ivec2(1, row), 0);
    vec3 root; mat3 tbn;
    rowFrame(row, root, tbn);
    if (h0.w < 0.5) {  // a guide
        fragColor = vec4(root + tbn * offsetAt(row, float(i), points), showGuides ? 1.0 : 0.0);
        return;
    }
    vec4 h2 = texelFetch(strandData, ivec2(2, row), 0);
    vec4 h3 = texelFetch(strandData, ivec2(3, row), 0);
    vec2 uv = h2.xy;
    float len = clamp(texture(lengthMap, uv).r * lengthScale, 0.0, 1.0);
    float x = float(i) * len;  // a shorter hair follows the first part of its guide
    vec3 p = root + tbn * offsetAt(row, x, points);
    int guide = int(h1.w + 0.5);
    vec3 groot; mat3 gtbn;
    rowFrame(guide, groot, gtbn);
    vec3 g = groot + gtbn * offsetAt(guide, x, points) + (root - groot);
    float pull = clamp(texture(clumpMap, uv).r * clumping, 0.0, 1.0) * float(i) / float(points - 1);
    p = mix(p, g, pull);
    float wanted = floor(texture(densityMap, h3.xy).r * densityScale * h2.w + 0.5);
    bool shown = showInterpolated && h2.z < wanted && texture(cutMap, uv).r >= 0.5;
    fragColor = vec4(p, shown ? 1.0 : 0.0);
}
