// The lash strands cut from the lash card (lashes.vert): about 70 per upper lid, 32 per lower,
// each a tapering line with its own length, lean and fan. Shared by the lash and its shadow pass.
#ifndef IRIS_LASHES_GLSL
#define IRIS_LASHES_GLSL

// An integer hash (exact on any compiler, unlike fract(sin(x))) of a strand number, in [0, 1).
float lashHash(float n) {
    uint x = uint(n) * 0x9E3779B1u;
    x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
    return float(x >> 8) / 16777216.0;
}

// Distance inside the strand at (along the lid, along the lash), in cells (negative: off it);
// upper: 1 on the upper lid.
float strand(vec2 lash, float upper) {
    float count = upper > 0.5 ? 70.0 : 32.0;
    float c = lash.x * count;
    float i = floor(c) + (upper > 0.5 ? 0.0 : 500.0);
    float tip = 0.65 + 0.35 * lashHash(i + 7.0);  // each lash its own length
    float lean = (lashHash(i) - 0.5) * 0.4 + (lashHash(i + 13.0) - 0.5) * 1.2 * lash.y * lash.y;
    float width = 0.32 * (1.0 - 0.85 * lash.y / tip);
    float d = abs(fract(c) - 0.5 - lean);
    return lash.y > tip ? -1.0 : width - d;
}
#endif
