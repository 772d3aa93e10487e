// Buffer A: counts frames in its own previous frame (iChannel0 is Buffer A itself).
void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    vec4 prev = texelFetch(iChannel0, ivec2(fragCoord), 0);
    fragColor = vec4(prev.x + stepSize(), iTime, float(iFrame), iResolution.x);
}
