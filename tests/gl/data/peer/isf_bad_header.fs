/*{
    "DESCRIPTION": "a trailing comma on line 4",
    "INPUTS": [
        {"NAME": "x", "TYPE": "float",},
    ]
}*/
void main() { gl_FragColor = vec4(1.0); }
