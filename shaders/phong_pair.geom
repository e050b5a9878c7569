#version 330 core
// Triangle pairs (app/render/pairs.py): corners A B C D arrive as lines_adjacency and
// leave as the strip A B C D, i.e. the triangles (A, B, C) and (C, B, D), which share the
// edge B C and agree on its corners' normals. Four vertices go out instead of six.
//
// Each triangle still gets its own field: the barycentric coordinates run over the strip
// with D in A's place (A = D = corner 0, B = 1, C = 2 in both), so f_lambda is right in
// both triangles, and so are V1 = l0 b01 + l2 b12 and V2 = l0 b20 (phong_tri.geom): they
// vanish at B, V2 at C too, and at C V1 is b_BC, the edge both triangles share. The flat
// face normal of flat mode goes with each triangle's provoking (last) vertex, C and D.
// Edge vectors: A->B, B->C, C->A, D->B (C->D follows from D->B and B->C).
#include "modes.glsl"
#include "interpolation.glsl"
#include "lighting.glsl"
layout(lines_adjacency) in;
#if MODE == MODE_GOURAUD
layout(triangle_strip, max_vertices = 6) out;  // each triangle lit from its own side
#else
layout(triangle_strip, max_vertices = 4) out;
#endif
#include "triangle_io.glsl"
vec3 n[4];

void put(int i, vec2 lambda, vec3 v1, vec3 v2) {
    f_world = g_world[i];
    PASS_UV(i);
#if MODE != MODE_FLAT
    f_normal = n[i];
#endif
#if CURVED
    f_lambda = lambda;
    f_v1 = v1;
    f_v2 = v2;
#endif
    gl_Position = gl_in[i].gl_Position;
}

#if MODE == MODE_GOURAUD
// corner i lit from the given side of its triangle, emitted
void lit(int i, float side) {
    put(i, vec2(0.0), vec3(0.0), vec3(0.0));
    f_color = shade(side * normalize(n[i]), normalize(u_eye - g_world[i]));
    EmitVertex();
}
#endif

void main() {
    for (int i = 0; i < 4; ++i) n[i] = u_normal_matrix * g_normal[i];
#if CURVED
    vec3 b_ab = u_normal_matrix * edge_bulge(g_normal[0], g_normal[1], g_edge[0]);
    vec3 b_bc = u_normal_matrix * edge_bulge(g_normal[1], g_normal[2], g_edge[1]);
    vec3 b_ca = u_normal_matrix * edge_bulge(g_normal[2], g_normal[0], g_edge[2]);
    vec3 b_db = u_normal_matrix * edge_bulge(g_normal[3], g_normal[1], g_edge[3]);
    vec3 b_cd = u_normal_matrix * edge_bulge(g_normal[2], g_normal[3], -(g_edge[3] + g_edge[1]));
#endif
#if MODE == MODE_GOURAUD
    // two separate triangles: a silhouette may run along B C, and the sides differ
    vec3 g1 = cross(g_world[1] - g_world[0], g_world[2] - g_world[0]);
    vec3 g2 = cross(g_world[1] - g_world[2], g_world[3] - g_world[2]);
    float s1 = dot(g1, u_eye - g_world[0]) >= 0.0 ? 1.0 : -1.0;
    float s2 = dot(g2, u_eye - g_world[2]) >= 0.0 ? 1.0 : -1.0;
    lit(0, s1);
    lit(1, s1);
    lit(2, s1);
    EndPrimitive();
    lit(2, s2);
    lit(1, s2);
    lit(3, s2);
#else
    vec3 zero = vec3(0.0);
#if CURVED
    // triangle A B C: corners 0 1 2; triangle C B D: D is corner 0, B 1, C 2. V1 and V2
    // are 0 at B and V2 at C as well, so the shared corners agree in both triangles.
    put(0, vec2(0.0, 0.0), b_ab, b_ca);
    EmitVertex();
    put(1, vec2(1.0, 0.0), zero, zero);
    EmitVertex();
    put(2, vec2(0.0, 1.0), b_bc, zero);
    EmitVertex();
    put(3, vec2(0.0, 0.0), b_db, b_cd);
    EmitVertex();
#else
    put(0, vec2(0.0), zero, zero);
    EmitVertex();
    put(1, vec2(0.0), zero, zero);
    EmitVertex();
    put(2, vec2(0.0), zero, zero);
  #if MODE == MODE_FLAT
    f_face = normalize(cross(g_world[1] - g_world[0], g_world[2] - g_world[0]));  // A B C
  #endif
    EmitVertex();
    put(3, vec2(0.0), zero, zero);
  #if MODE == MODE_FLAT
    f_face = normalize(cross(g_world[1] - g_world[2], g_world[3] - g_world[2]));  // C B D
  #endif
    EmitVertex();
#endif
#endif
}
