// The world direction through each pixel of the face being drawn.
in vec2 v_uv;
out vec4 fragColor;
uniform mat4 u_faceView;
uniform mat4 u_faceProjection;
uniform int u_face;
void main() {
    vec4 eye = inverse(u_faceProjection) * vec4(v_uv * 2.0 - 1.0, 1.0, 1.0);
    vec3 world = (inverse(u_faceView) * vec4(eye.xyz / eye.w, 0.0)).xyz;
    fragColor = vec4(normalize(world), float(u_face));
}
