// The radiance cube reduced for the blurs: each texel of the small cube is the box average of
// the f x f texels of the big one it covers (f = big / small face size), face by face. For an
// even f, each filtered fetch sits on the corner shared by 2 x 2 texels and averages them
// exactly, so a 96 -> 24 reduction costs 4 fetches per texel. The blurs that follow are 30
// degrees wide: the reduced cube loses nothing they keep.
#include "cube.glsl"

out vec4 fragColor;

uniform samplerCube u_source;  // @hidden bound by the graph: the full-size radiance cube
uniform int u_face;
uniform vec2 u_texelSize;      // of the reduced cube being written

void main() {
    float big = float(textureSize(u_source, 0).x);
    int f = max(int(big * u_texelSize.x + 0.5), 1);  // big texels per small texel
    vec2 corner = floor(gl_FragCoord.xy) * float(f);  // lower-left corner, in big texels
    vec4 sum = vec4(0.0);
    if (f % 2 == 0) {
        int h = f / 2;
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < h; ++i)
                sum += texture(u_source, cubeFaceDirection(u_face, (corner + vec2(2 * i + 1, 2 * j + 1)) / big));
        fragColor = sum / float(h * h);
    } else {
        for (int j = 0; j < f; ++j)
            for (int i = 0; i < f; ++i)
                sum += texture(u_source, cubeFaceDirection(u_face, (corner + vec2(i, j) + 0.5) / big));
        fragColor = sum / float(f * f);
    }
}
