/*{
    "DESCRIPTION": "Three passes: a persistent float accumulator, a half-size copy, the output",
    "ISFVSN": "2",
    "INPUTS": [
        {"NAME": "gain", "TYPE": "float", "DEFAULT": 1.0, "MIN": 0.0, "MAX": 4.0}
    ],
    "PASSES": [
        {"TARGET": "accum", "PERSISTENT": true, "FLOAT": true},
        {"TARGET": "small", "WIDTH": "$WIDTH/2", "HEIGHT": "$HEIGHT/2", "FLOAT": true},
        {}
    ]
}*/

void main() {
    if (PASSINDEX == 0) {
        vec4 prev = IMG_THIS_PIXEL(accum);
        gl_FragColor = vec4(prev.x + gain, RENDERSIZE, 1.0);
    } else if (PASSINDEX == 1) {
        gl_FragColor = vec4(IMG_NORM_PIXEL(accum, isf_FragNormCoord).x, RENDERSIZE, 1.0);
    } else {
        gl_FragColor = vec4(IMG_THIS_PIXEL(small).x / 255.0, 0.0, 0.0, 1.0);
    }
}
