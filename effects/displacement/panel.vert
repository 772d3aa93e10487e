// The displaced panel: a plane stood up to face the camera, then tilted back by viewAngle
// about its horizontal axis, so one slider goes from a wall seen head-on (0) to a floor seen
// at a grazing angle (75-85). Outputs the world-space frame the fragment shader traces in.
in vec3 a_position;
in vec3 a_normal;
in vec2 a_uv;
in vec4 a_tangent;

uniform mat4 u_model;
uniform mat4 u_viewProjection;

/// @range(0, 85) @group("Scene") @label("View angle") @tip("Degrees between the panel normal and the view direction at the centre")
uniform float viewAngle = 35.0;
/// @group("Scene") @label("Wall") @tip("A wall along the panel's top edge, at right angles to it (a floor meeting a wall)")
uniform bool showWall = false;

out vec3 v_worldPos;
out vec3 v_normal;
out vec4 v_tangent;
out vec2 v_uv;

void main() {
    float a = radians(viewAngle);
    // Rotation about +X by -a: the top edge leans away from the camera.
    mat3 tilt = mat3(1.0, 0.0, 0.0,
                     0.0, cos(a), -sin(a),
                     0.0, sin(a), cos(a));
    mat3 m = tilt * mat3(u_model);
    vec3 world = tilt * (u_model * vec4(a_position, 1.0)).xyz;
    v_worldPos = world;
    v_normal = normalize(m * a_normal);
    v_tangent = vec4(normalize(m * a_tangent.xyz), a_tangent.w);
    v_uv = a_uv;
    gl_Position = u_viewProjection * vec4(world, 1.0);
}
