in vec3 v_worldPos;
in vec3 v_normal;
layout(location = 0) out vec4 outNormal;
layout(location = 1) out vec4 outWorld;
void main() {
    outNormal = vec4(normalize(v_normal), 1.0);
    outWorld = vec4(v_worldPos, 1.0);
}
