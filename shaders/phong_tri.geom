#version 330 core
// Triangles: forms each edge's quadratic (b01, b12, b20) and hands the field to the
// rasterizer as linear pieces. N(l) = sum l_i n_i - sum_{i<j} l_i l_j b_ij
//                                   = sum l_i n_i - l1 V1 - l2 V2,
// with V1 = l0 b01 + l2 b12 and V2 = l0 b20 linear in l: the rasterizer interpolates the
// linear normal, V1, V2 and (l1, l2), and the fragment shader adds two products, much as
// the paper's forward differences add two vectors per pixel. No flat outputs: on llvmpipe
// every output of every emitted vertex costs, and flat ones no less.
//
// The host winds every triangle to agree with its normals (app/render/geometry.py), so
// gl_FrontFacing tells the fragment shader which side of the surface it sees and the
// corners go out in order, with no branch per primitive.
#include "modes.glsl"
#include "interpolation.glsl"
#include "lighting.glsl"
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
#include "triangle_io.glsl"
vec3 n[3];
#if CURVED
vec3 b[3];
#endif

void emit(int i, vec3 face_or_side) {
    f_world = g_world[i];
    PASS_UV(i);
#if MODE == MODE_FLAT
    if (i == 2) f_face = face_or_side;  // the provoking vertex (last-vertex convention)
#else
    f_normal = n[i];
#endif
#if MODE == MODE_GOURAUD
    f_color = shade(face_or_side.x * normalize(n[i]), normalize(u_eye - g_world[i]));
#endif
#if CURVED
    f_lambda = vec2(i == 1, i == 2);
    f_v1 = i == 0 ? b[0] : (i == 2 ? b[1] : vec3(0.0));
    f_v2 = i == 0 ? b[2] : vec3(0.0);
#endif
    gl_Position = gl_in[i].gl_Position;
    EmitVertex();
}

void main() {
    for (int i = 0; i < 3; ++i) n[i] = u_normal_matrix * g_normal[i];
#if CURVED
    for (int i = 0; i < 3; ++i) b[i] = u_normal_matrix * edge_bulge(g_normal[i], g_normal[(i + 1) % 3], g_edge[i]);
#endif
#if MODE == MODE_FLAT
    vec3 extra = normalize(cross(g_world[1] - g_world[0], g_world[2] - g_world[0]));
#elif MODE == MODE_GOURAUD
    // light the corners on the side of the surface that faces the camera
    vec3 g = cross(g_world[1] - g_world[0], g_world[2] - g_world[0]);
    vec3 extra = vec3(dot(g, u_eye - g_world[0]) >= 0.0 ? 1.0 : -1.0);
#else
    vec3 extra = vec3(0.0);
#endif
    // constant indices: no indirect addressing of the inputs; the strip ends by itself
    emit(0, extra);
    emit(1, extra);
    emit(2, extra);
}
