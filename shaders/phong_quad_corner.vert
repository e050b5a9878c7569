#version 330 core
// Quads without a geometry shader (the "corners" pipeline, app/render/renderer.py): each
// quad's four corners are vertices of their own, drawn as the triangles (0, 1, 3) and
// (3, 1, 2), the strip phong_quad.geom emits, and every corner carries what that shader
// forms once per quad, made on the host (ShadingGeometry.quad_corner_arrays): its position
// in the quad's plane, the four corners' positions there, the corner normals and (curved
// modes) the four edges' b. The fragment shader is phong.frag's QUAD branch, unchanged.
#include "modes.glsl"
in vec3 in_position;
in vec2 in_plane;         // this corner in the quad's plane (corner 0 at the origin)
in vec4 in_q12;           // corners 1 and 2 in that plane
in vec2 in_q3;            // corner 3
in vec3 in_n0;            // the corner normals, object space
in vec3 in_n1;
in vec3 in_n2;
in vec3 in_n3;
#if CURVED
in vec3 in_b0;            // b01, b32, b03, b12, object space
in vec3 in_b1;
in vec3 in_b2;
in vec3 in_b3;
#endif
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
out vec3 f_world;
out vec2 f_plane;
flat out vec4 f_q12;
flat out vec2 f_q3;
flat out vec3 f_v[4];
#if CURVED
flat out vec3 f_b[4];
#endif
void main() {
    f_world = (u_model * vec4(in_position, 1.0)).xyz;
    f_plane = in_plane;
    f_q12 = in_q12;
    f_q3 = in_q3;
    f_v[0] = u_normal_matrix * in_n0;
    f_v[1] = u_normal_matrix * in_n1;
    f_v[2] = u_normal_matrix * in_n2;
    f_v[3] = u_normal_matrix * in_n3;
#if CURVED
    f_b[0] = u_normal_matrix * in_b0;
    f_b[1] = u_normal_matrix * in_b1;
    f_b[2] = u_normal_matrix * in_b2;
    f_b[3] = u_normal_matrix * in_b3;
#endif
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
