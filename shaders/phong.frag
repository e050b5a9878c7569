#version 330 core
// Per-fragment shading for one MODE (flat, gouraud, linear, quadratic); QUAD is defined
// for the quad program. Writes the AOVs its target has (outputs.glsl).
// Normals and b vectors arrive in world space (see phong.vert and the geometry shaders).
#include "modes.glsl"
#include "interpolation.glsl"
#include "lighting.glsl"
in vec3 f_world;
#if MODE == MODE_FLAT
flat in vec3 f_face;
#elif defined(QUAD)
in vec2 f_plane;
flat in vec4 f_q12;
flat in vec2 f_q3;
flat in vec3 f_v[4];
#else
in vec3 f_normal;
#endif
#if MODE == MODE_GOURAUD && defined(QUAD)
flat in vec3 f_n[4];
#elif MODE == MODE_GOURAUD
in vec3 f_color;
#endif
#if MODE == MODE_QUADRATIC && defined(QUAD)
flat in vec3 f_b[4];
#elif MODE == MODE_QUADRATIC
in vec2 f_lambda;
in vec3 f_v1;    // l0 b01 + l2 b12 (phong_tri.geom)
in vec3 f_v2;    // l0 b20
#endif
uniform vec3 u_eye;
#include "outputs.glsl"
void main() {
#if MODE != MODE_FLAT && defined(QUAD)
    vec2 uv = clamp(inverse_bilinear(f_plane, vec2(0.0), f_q12.xy, f_q12.zw, f_q3), 0.0, 1.0);
#endif
#if MODE == MODE_FLAT
    vec3 n = f_face;
#elif MODE == MODE_GOURAUD && defined(QUAD)
    vec3 color = mix(mix(f_v[0], f_v[1], uv.x), mix(f_v[3], f_v[2], uv.x), uv.y);
    vec3 n = normalize(quad_normal(uv, f_n[0], f_n[1], f_n[2], f_n[3],
                                   vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0), false));
#elif MODE == MODE_GOURAUD
    vec3 color = f_color;
    vec3 n = normalize(f_normal);
#elif defined(QUAD)
  #if MODE == MODE_QUADRATIC
    vec3 field = quad_normal(uv, f_v[0], f_v[1], f_v[2], f_v[3], f_b[0], f_b[1], f_b[2], f_b[3], true);
  #else
    vec3 field = quad_normal(uv, f_v[0], f_v[1], f_v[2], f_v[3], vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0), false);
  #endif
    vec3 n = normalize(field);
#else
    vec3 field = f_normal;  // sum l_i n_i, from the rasterizer
  #if MODE == MODE_QUADRATIC
    field -= f_lambda.x * f_v1 + f_lambda.y * f_v2;  // - sum_{i<j} l_i l_j b_ij
  #endif
    vec3 n = normalize(field);
#endif
#if MODE != MODE_GOURAUD
    // two-sided lighting: primitives are emitted in the winding of their normals, so the
    // back face is the side the normals point away from
    vec3 color = shade(gl_FrontFacing ? n : -n, normalize(u_eye - f_world));
#endif
    write_outputs(color, n, f_world);
}
