#version 330 core
// Per-fragment shading: u_mode 0 flat, 1 gouraud, 2 linear (per-fragment Phong), 3 the
// paper's quadratic interpolation. QUAD is defined for the quad program.
#include "interpolation.glsl"
#include "lighting.glsl"
in vec3 f_world;
in vec3 f_weights;
flat in vec3 f_n[4];
flat in vec3 f_b[4];
flat in vec3 f_color[4];
flat in vec3 f_face;
flat in float f_winding;
#ifdef QUAD
flat in vec3 f_q[4];
flat in vec3 f_axis[3];
#endif
uniform mat3 u_normal_matrix;
uniform vec3 u_eye;
uniform int u_mode;
layout(location = 0) out vec4 out_beauty;
layout(location = 1) out vec4 out_normal;    // world space, unit, oriented like the mesh
layout(location = 2) out vec4 out_position;  // world space
void main() {
#ifdef QUAD
    vec3 d = f_weights - f_axis[0];
    vec2 uv = inverse_bilinear(vec2(dot(d, f_axis[1]), dot(d, f_axis[2])),
                               f_q[0].xy, f_q[1].xy, f_q[2].xy, f_q[3].xy);
    uv = clamp(uv, 0.0, 1.0);
    vec3 n_obj = quad_normal(uv, f_n[0], f_n[1], f_n[2], f_n[3], f_b[0], f_b[1], f_b[2], f_b[3], u_mode == 3);
    vec4 w4 = vec4((1.0 - uv.x) * (1.0 - uv.y), uv.x * (1.0 - uv.y), uv.x * uv.y, (1.0 - uv.x) * uv.y);
#else
    vec3 n_obj = triangle_normal(f_weights, f_n[0], f_n[1], f_n[2], f_b[0], f_b[1], f_b[2], u_mode == 3);
    vec4 w4 = vec4(f_weights, 0.0);
#endif
    vec3 n = u_mode == 0 ? f_face : normalize(u_normal_matrix * n_obj);
    vec3 to_eye = normalize(u_eye - f_world);
    // two-sided lighting: seen from the side the normals point away from, turn them round
    bool front = gl_FrontFacing == (f_winding > 0.0);
    vec3 lit_n = front ? n : -n;
    vec3 color;
    if (u_mode == 1) {
        color = w4.x * f_color[0] + w4.y * f_color[1] + w4.z * f_color[2] + w4.w * f_color[3];
        if (!front) color = shade(lit_n, to_eye);  // gouraud's corner colours are front-side
    } else {
        color = shade(lit_n, to_eye);
    }
    out_beauty = encode(color);
    out_normal = vec4(n, 1.0);
    out_position = vec4(f_world, 1.0);
}
