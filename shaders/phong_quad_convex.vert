#version 330 core
// Convex quads without a geometry shader (the "corners" pipeline, app/render/renderer.py):
// as phong_quad_corner.vert, the triangles (0, 1, 3) and (3, 1, 2) of each quad's own four
// corners, but in place of the plane positions each corner carries the inverse bilinear
// map's coefficients that are affine in the point (k0, k1, j0 at this corner), which the
// rasterizer interpolates, and those constant per quad (k2, j2 and their reciprocals), and
// in place of the corner normals and b the field's coefficients as a polynomial in (u, v),
// all made on the host (ShadingGeometry.quad_corner_arrays). Only quads convex with room to
// spare come here: for them the point's root of the map is known (interpolation.glsl,
// convex_inverse_bilinear); trapezoids go through phong_trapezoid.vert. The fragment shader
// is phong.frag's QUAD branch with QUAD_CONVEX.
#include "modes.glsl"
#include "interpolation.glsl"
in vec3 in_position;
in vec3 in_k;             // k0, k1, j0 at this corner
in vec4 in_k2;            // k2, j2, 1 / k2, 1 / j2
in vec3 in_c0;            // the field's coefficients (interpolation.glsl, quad_field),
in vec3 in_c1;            // object space
in vec3 in_c2;
in vec3 in_c3;
#if CURVED
in vec3 in_c4;
in vec3 in_c5;
in vec3 in_c6;
in vec3 in_c7;
#endif
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
out vec3 f_world;
out vec3 f_k;
flat out vec4 f_k2;
flat out vec3 f_c[QUAD_TERMS];
void main() {
    f_world = (u_model * vec4(in_position, 1.0)).xyz;
    f_k = in_k;
    f_k2 = in_k2;
    f_c[0] = u_normal_matrix * in_c0;
    f_c[1] = u_normal_matrix * in_c1;
    f_c[2] = u_normal_matrix * in_c2;
    f_c[3] = u_normal_matrix * in_c3;
#if CURVED
    f_c[4] = u_normal_matrix * in_c4;
    f_c[5] = u_normal_matrix * in_c5;
    f_c[6] = u_normal_matrix * in_c6;
    f_c[7] = u_normal_matrix * in_c7;
#endif
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
