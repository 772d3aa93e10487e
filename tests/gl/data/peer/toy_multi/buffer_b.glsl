// Buffer B: the date, the frame time and Buffer A's size (iChannel0 is Buffer A, this frame).
void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    fragColor = vec4(iDate.x, iTimeDelta, iChannelResolution[0].x, texelFetch(iChannel0, ivec2(fragCoord), 0).x);
}
