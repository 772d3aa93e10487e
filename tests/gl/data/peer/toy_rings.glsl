// Shadertoy: rotating palette rings (functions, a #define and a const before mainImage).
#define PI 3.14159265
const float RINGS = 6.0;
mat2 rot(float a) { float c = cos(a), s = sin(a); return mat2(c, -s, s, c); }
vec3 palette(float t) { return 0.5 + 0.5 * cos(2.0 * PI * (t + vec3(0.0, 0.33, 0.67))); }
void mainImage( out vec4 fragColor, in vec2 fragCoord )
{
    vec2 uv = (2.0 * fragCoord - iResolution.xy) / iResolution.y;
    uv *= rot(iTime * 0.2);
    float d = length(uv);
    vec3 col = palette(d * RINGS - iTime) * smoothstep(1.2, 0.0, d);
    col += texture(iChannel0, uv).rgb * 0.0;
    if (iMouse.z > 0.0) col *= 0.5;
    fragColor = vec4(col, 1.0);
}
