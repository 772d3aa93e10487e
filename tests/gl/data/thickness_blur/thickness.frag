// Method B: +view depth on back faces, -view depth on front faces; the sum is the chord length.
in vec3 v_worldPos;
out vec4 fragColor;
uniform mat4 u_view;
uniform float refDepth = 3.0;  // subtracted so fp16 keeps its precision near the object
void main() {
    float d = -(u_view * vec4(v_worldPos, 1.0)).z - refDepth;
    fragColor = vec4(gl_FrontFacing ? -d : d, 0.0, 0.0, 1.0);
}
