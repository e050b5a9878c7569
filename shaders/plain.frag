#version 330 core
// Linearly interpolated normals, normalized per fragment, the same lighting as phong.frag.
#include "lighting.glsl"
in vec3 f_world;
in vec3 f_normal;
uniform vec3 u_eye;
#include "outputs.glsl"
void main() {
    vec3 n = normalize(f_normal);
    vec3 to_eye = normalize(u_eye - f_world);
    write_outputs(shade(gl_FrontFacing ? n : -n, to_eye), n, f_world);
}
