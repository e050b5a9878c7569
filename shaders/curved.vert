#version 410 core
// --geometry curved: corners go to the tessellation control shader untransformed (object
// space); gl_Position only sizes the edges on the screen (curved.tesc).
in vec3 in_position;
in vec3 in_normal;
uniform mat4 u_mvp;
out vec3 c_position;
out vec3 c_normal;
void main() {
    c_position = in_position;
    c_normal = in_normal;
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
