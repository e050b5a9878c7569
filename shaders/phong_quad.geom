#version 330 core
// Quads arrive as lines_adjacency (four corners in face order, wound by the host to agree
// with their normals) and leave as a two-triangle strip. Every fragment gets its position in the quad's plane, from which the fragment
// shader inverts the bilinear map: the quad is shaded as a quad, not as two triangles.
// (Bilinear parameters are invariant under affine maps, so world space serves.)
#include "modes.glsl"
#include "interpolation.glsl"
#include "lighting.glsl"
layout(lines_adjacency) in;
layout(triangle_strip, max_vertices = 4) out;
in vec3 g_world[];
in vec3 g_normal[];            // object space
in vec3 g_edge[];              // object space, corner k -> k + 1
uniform mat3 u_normal_matrix;
uniform vec3 u_eye;
out vec3 f_world;
#include "texcoord_io.glsl"
#if MODE == MODE_FLAT
flat out vec3 f_face;
#else
out vec2 f_plane;              // the fragment in the quad's plane (corner 0 at the origin)
flat out vec4 f_q12;           // corners 1 and 2 in that plane
flat out vec2 f_q3;            // corner 3
flat out vec3 f_v[4];          // gouraud: the lit corners; otherwise the corner normals
#endif
#if MODE == MODE_GOURAUD
flat out vec3 f_n[4];          // gouraud: the corner normals, for the normal AOV
#endif
#if CURVED
flat out vec3 f_b[4];          // b01, b32, b03, b12
#endif
void main() {
    vec3 p[4] = vec3[4](g_world[0], g_world[1], g_world[2], g_world[3]);
    vec3 nw[4];
    for (int k = 0; k < 4; ++k) nw[k] = u_normal_matrix * g_normal[k];
#if CURVED
    // b01, b32, b03, b12: each edge's b is the same both ways
    vec3 b[4] = vec3[4](edge_bulge(g_normal[0], g_normal[1], g_edge[0]), edge_bulge(g_normal[2], g_normal[3], g_edge[2]),
                        edge_bulge(g_normal[3], g_normal[0], g_edge[3]), edge_bulge(g_normal[1], g_normal[2], g_edge[1]));
    for (int k = 0; k < 4; ++k) b[k] = u_normal_matrix * b[k];
#endif
    // the host winds every quad to agree with its normals (app/render/geometry.py)
    vec3 g = cross(p[2] - p[0], p[3] - p[1]);
    const int strip[4] = int[4](0, 1, 3, 2);  // covers the quad, in its winding
    vec3 nrm = normalize(g);
    vec3 ex = p[1] - p[0];
    ex = normalize(ex - dot(ex, nrm) * nrm);
    vec3 ey = cross(nrm, ex);
    vec2 q[4];
    for (int k = 0; k < 4; ++k) q[k] = vec2(dot(p[k] - p[0], ex), dot(p[k] - p[0], ey));
#if MODE == MODE_FLAT
    vec3 face = nrm;
#elif MODE == MODE_GOURAUD
    float side = dot(g, u_eye - p[0]) >= 0.0 ? 1.0 : -1.0;
    vec3 v[4];
    for (int k = 0; k < 4; ++k) v[k] = shade(side * normalize(nw[k]), normalize(u_eye - p[k]));
#else
    vec3 v[4] = nw;
#endif
    for (int s = 0; s < 4; ++s) {
        int i = strip[s];
        f_world = p[i];
        PASS_UV(i);
#if MODE == MODE_FLAT
        f_face = face;
#else
        f_plane = q[i];
        f_q12 = vec4(q[1], q[2]);
        f_q3 = q[3];
        for (int k = 0; k < 4; ++k) f_v[k] = v[k];
#endif
#if CURVED
        for (int k = 0; k < 4; ++k) f_b[k] = b[k];
#elif MODE == MODE_GOURAUD
        for (int k = 0; k < 4; ++k) f_n[k] = nw[k];
#endif
        gl_Position = gl_in[i].gl_Position;
        EmitVertex();
    }
    EndPrimitive();
}
