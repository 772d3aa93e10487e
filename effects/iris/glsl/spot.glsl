// The spot light's camera: the shadow pass renders depth with it, the eye and the skin look the
// traced points up with it, so both sides build the same matrix from the same sliders.
#ifndef IRIS_SPOT_GLSL
#define IRIS_SPOT_GLSL

uniform vec3 spotPosition = vec3(2.0, 3.2, 4.4);  // @range(-6, 6) @group("Spot light")
uniform vec3 spotTarget = vec3(0.0, 0.0, 0.0);    // @range(-2, 2) @group("Spot light") @tip("Where the spot aims")
uniform float spotAngle = 22.0;  // @range(5, 45) @group("Spot light") @label("Cone half-angle (degrees)")

const float SPOT_NEAR = 1.0;
const float SPOT_FAR = 20.0;

mat4 spotViewProjection() {
    vec3 f = normalize(spotTarget - spotPosition);
    vec3 up = abs(f.y) > 0.99 ? vec3(0.0, 0.0, 1.0) : vec3(0.0, 1.0, 0.0);
    vec3 s = normalize(cross(f, up));
    vec3 u = cross(s, f);
    mat4 view = mat4(vec4(s.x, u.x, -f.x, 0.0), vec4(s.y, u.y, -f.y, 0.0), vec4(s.z, u.z, -f.z, 0.0),
                     vec4(-dot(s, spotPosition), -dot(u, spotPosition), dot(f, spotPosition), 1.0));
    float t = 1.0 / tan(radians(min(spotAngle * 1.1, 80.0)));  // the map covers the cone, a little wider
    float n = SPOT_NEAR, fa = SPOT_FAR;
    mat4 proj = mat4(vec4(t, 0.0, 0.0, 0.0), vec4(0.0, t, 0.0, 0.0), vec4(0.0, 0.0, (fa + n) / (n - fa), -1.0),
                     vec4(0.0, 0.0, 2.0 * fa * n / (n - fa), 0.0));
    return proj * view;
}
#endif
