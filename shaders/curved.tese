#version 410 core
// --geometry curved: places each tessellated vertex on the curved patch (curved.glsl) and
// hands the fragment shader the vertex's face parameters (l for triangles, (u, v) for quads,
// QUAD), at which curved.frag evaluates the normal field of the MODE, as the flat path does.
// Triangle: the cubic Bezier triangle of the three edge cubics with the PN triangles'
// centre b111 = E + (E - V) / 2. Quad p0 p1 p2 p3 at (u, v) = (0,0) (1,0) (1,1) (0,1): the
// Coons patch of its four edge cubics. Points on an edge (a parameter exactly 0 or 1, as
// the tessellator gives them) are evaluated on the edge's cubic by edge_point, the same floats
// from both faces.
#if QUAD
layout(quads, equal_spacing, ccw) in;
#else
layout(triangles, equal_spacing, ccw) in;
#endif
#include "modes.glsl"
#include "interpolation.glsl"
#include "curved.glsl"
in vec3 e_position[];
in vec3 e_normal[];           // unit, object space
uniform mat4 u_mvp;
out vec3 f_world;             // object space (u_model is the identity)
uniform mat3 u_normal_matrix;
#if QUAD
out vec2 f_uv;
flat out vec3 f_n[4];         // the corner normals
flat out vec3 f_b[4];         // b01, b32, b03, b12 of the MODE (edge_bulge)
#else
out vec3 f_lambda;
flat out vec3 f_n[3];
flat out vec3 f_b[3];         // b01, b12, b20
#endif

#if QUAD
vec3 patch_point(vec2 uv) {
    vec3 p0 = e_position[0], p1 = e_position[1], p2 = e_position[2], p3 = e_position[3];
    vec3 n0 = e_normal[0], n1 = e_normal[1], n2 = e_normal[2], n3 = e_normal[3];
    float u = uv.x, v = uv.y;
    if (v == 0.0) return edge_point(p0, n0, p1, n1, u);
    if (v == 1.0) return edge_point(p3, n3, p2, n2, u);
    if (u == 0.0) return edge_point(p0, n0, p3, n3, v);
    if (u == 1.0) return edge_point(p1, n1, p2, n2, v);
    vec3 c01 = cubic(p0, edge_control(p0, n0, p1), edge_control(p1, n1, p0), p1, u);
    vec3 c32 = cubic(p3, edge_control(p3, n3, p2), edge_control(p2, n2, p3), p2, u);
    vec3 c03 = cubic(p0, edge_control(p0, n0, p3), edge_control(p3, n3, p0), p3, v);
    vec3 c12 = cubic(p1, edge_control(p1, n1, p2), edge_control(p2, n2, p1), p2, v);
    vec3 bilinear = mix(mix(p0, p1, u), mix(p3, p2, u), v);
    return (1.0 - v) * c01 + v * c32 + (1.0 - u) * c03 + u * c12 - bilinear;
}
#else
vec3 patch_point(vec3 l) {
    vec3 p0 = e_position[0], p1 = e_position[1], p2 = e_position[2];
    vec3 n0 = e_normal[0], n1 = e_normal[1], n2 = e_normal[2];
    if (l.z == 0.0) return edge_point(p0, n0, p1, n1, l.y);
    if (l.x == 0.0) return edge_point(p1, n1, p2, n2, l.z);
    if (l.y == 0.0) return edge_point(p2, n2, p0, n0, l.x);
    vec3 b210 = edge_control(p0, n0, p1), b120 = edge_control(p1, n1, p0);
    vec3 b021 = edge_control(p1, n1, p2), b012 = edge_control(p2, n2, p1);
    vec3 b102 = edge_control(p2, n2, p0), b201 = edge_control(p0, n0, p2);
    vec3 e = (b210 + b120 + b021 + b012 + b102 + b201) / 6.0;
    vec3 b111 = e + (e - (p0 + p1 + p2) / 3.0) / 2.0;
    float u = l.x, v = l.y, w = l.z;
    return (u * u * u) * p0 + (v * v * v) * p1 + (w * w * w) * p2
         + (3.0 * u * u * v) * b210 + (3.0 * u * v * v) * b120
         + (3.0 * v * v * w) * b021 + (3.0 * v * w * w) * b012
         + (3.0 * w * w * u) * b102 + (3.0 * w * u * u) * b201
         + (6.0 * u * v * w) * b111;
}
#endif

void main() {
#if QUAD
    const ivec2 edges[4] = ivec2[4](ivec2(0, 1), ivec2(3, 2), ivec2(0, 3), ivec2(1, 2));
    for (int k = 0; k < 4; ++k) {
        f_n[k] = u_normal_matrix * e_normal[k];
        ivec2 e = edges[k];
        f_b[k] = u_normal_matrix * edge_bulge(e_normal[e.x], e_normal[e.y], e_position[e.y] - e_position[e.x]);
    }
#else
    for (int k = 0; k < 3; ++k) {
        f_n[k] = u_normal_matrix * e_normal[k];
        int j = (k + 1) % 3;
        f_b[k] = u_normal_matrix * edge_bulge(e_normal[k], e_normal[j], e_position[j] - e_position[k]);
    }
#endif
#if QUAD
    f_uv = gl_TessCoord.xy;
    f_world = patch_point(f_uv);
#else
    f_lambda = gl_TessCoord;
    f_world = patch_point(f_lambda);
#endif
    gl_Position = u_mvp * vec4(f_world, 1.0);
}
