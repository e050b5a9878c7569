#version 330 core
// The viewer's overlays (wireframe, normal whiskers): world-space lines, pulled slightly
// towards the camera so they win the depth test against the surface they lie on.
in vec3 in_position;
uniform mat4 u_mvp;
void main() {
    gl_Position = u_mvp * vec4(in_position, 1.0);
    gl_Position.z -= 2e-4 * gl_Position.w;
}
