#pragma once
// a syntax error on line 5 when BREAK_NOISE is defined
float hash(vec2 p) {
#ifdef BREAK_NOISE
    return fract(dot(p, vec2(0.1, 0.2))) oops;
#endif
    return fract(dot(p, vec2(0.1, 0.2)));
}
