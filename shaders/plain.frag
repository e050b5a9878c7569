#version 330 core
// Linearly interpolated normals, normalized per fragment, the same lighting as phong.frag.
#include "lighting.glsl"
in vec3 f_world;
in vec3 f_normal;
uniform vec3 u_eye;
layout(location = 0) out vec4 out_beauty;
layout(location = 1) out vec4 out_normal;
layout(location = 2) out vec4 out_position;
void main() {
    vec3 n = normalize(f_normal);
    vec3 to_eye = normalize(u_eye - f_world);
    out_beauty = encode(shade(gl_FrontFacing ? n : -n, to_eye));
    out_normal = vec4(n, 1.0);
    out_position = vec4(f_world, 1.0);
}
