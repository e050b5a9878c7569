#version 330 core
// The cheapest per-fragment Phong pipeline (no geometry shader): the baseline of
// `phong-revisited bench render`.
in vec3 in_position;
in vec3 in_normal;
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
out vec3 f_world;
out vec3 f_normal;
void main() {
    f_world = (u_model * vec4(in_position, 1.0)).xyz;
    f_normal = u_normal_matrix * in_normal;
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
