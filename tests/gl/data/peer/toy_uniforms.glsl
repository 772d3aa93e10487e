// Shadertoy: writes its inputs so a test can read them back.
void mainImage(out vec4 fragColor, in vec2 fragCoord) {
    vec2 uv = fragCoord / iResolution.xy;
    fragColor = vec4(iResolution.x / 255.0, iTime / 10.0, float(iFrame) / 255.0, iResolution.z);
    if (uv.x > 0.5) fragColor = vec4(iMouse.xy / 255.0, iMouse.zw / 255.0);
}
