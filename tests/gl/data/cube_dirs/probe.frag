// Look both cubes up along a spherical Fibonacci set of directions, one per pixel.
out vec4 outDirs;
out vec4 outRays;
out vec4 outUsed;
uniform samplerCube u_dirs;
uniform samplerCube u_rays;
uniform vec2 u_resolution;
void main() {
    float n = u_resolution.x * u_resolution.y;
    float i = floor(gl_FragCoord.y) * u_resolution.x + floor(gl_FragCoord.x);
    float z = 1.0 - (2.0 * i + 1.0) / n;
    float phi = 2.39996323 * i;
    float r = sqrt(max(0.0, 1.0 - z * z));
    vec3 d = vec3(r * cos(phi), r * sin(phi), z);
    outDirs = texture(u_dirs, d);
    outRays = texture(u_rays, d);
    outUsed = vec4(d, 1.0);
}
