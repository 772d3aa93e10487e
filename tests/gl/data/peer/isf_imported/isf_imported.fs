/*{
    "DESCRIPTION": "Samples an IMPORTED image by pixel and by normalised coordinate",
    "ISFVSN": "2",
    "IMPORTED": {"ramp": {"PATH": "ramp.png"}},
    "INPUTS": []
}*/
void main() {
    vec4 a = IMG_PIXEL(ramp, vec2(2.5, 0.5));
    vec4 b = IMG_NORM_PIXEL(ramp, vec2(0.9, 0.5));
    gl_FragColor = vec4(a.r, b.r, IMG_SIZE(ramp) / 255.0);
}
