/*{
    "DESCRIPTION": "Writes its inputs and built-ins so a test can read them back",
    "CREDIT": "fxlab tests",
    "ISFVSN": "2",
    "CATEGORIES": ["Generator", "Test"],
    "INPUTS": [
        {"NAME": "level", "TYPE": "float", "DEFAULT": 0.25, "MIN": 0.0, "MAX": 2.0, "LABEL": "Level"},
        {"NAME": "tint", "TYPE": "color", "DEFAULT": [1.0, 0.5, 0.0, 1.0]},
        {"NAME": "flip", "TYPE": "bool", "DEFAULT": true},
        {"NAME": "mode", "TYPE": "long", "VALUES": [0, 1, 2], "LABELS": ["Soft", "Hard", "Off"], "DEFAULT": 1},
        {"NAME": "steps", "TYPE": "long", "VALUES": [2, 4, 8], "LABELS": ["Two", "Four", "Eight"], "DEFAULT": 4},
        {"NAME": "center", "TYPE": "point2D", "DEFAULT": [0.25, 0.75], "MIN": [0, 0], "MAX": [1, 1]},
        {"NAME": "kick", "TYPE": "event"},
        {"NAME": "inputImage", "TYPE": "image"}
    ]
}*/

void main() {
    vec2 uv = isf_FragNormCoord;
    if (uv.x < 0.25) gl_FragColor = vec4(RENDERSIZE / 255.0, TIME / 10.0, float(FRAMEINDEX) / 255.0);
    else if (uv.x < 0.5) gl_FragColor = vec4(level, float(mode) / 4.0, float(steps) / 16.0, flip ? 1.0 : 0.0);
    else if (uv.x < 0.75) gl_FragColor = vec4(tint.rgb, center.y);
    else gl_FragColor = vec4(float(PASSINDEX), kick ? 1.0 : 0.0, IMG_SIZE(inputImage) / 255.0);
}
