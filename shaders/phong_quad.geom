#version 330 core
// Quads arrive as lines_adjacency (four corners in face order) and leave as a two-triangle
// strip. Every fragment gets its position in the quad's plane, from which the fragment
// shader inverts the bilinear map: the quad is shaded as a quad, not as two triangles.
// (Bilinear parameters are invariant under affine maps, so world space serves.)
#include "modes.glsl"
#include "lighting.glsl"
layout(lines_adjacency) in;
layout(triangle_strip, max_vertices = 4) out;
in vec3 g_world[];
in vec3 g_normal[];
in vec3 g_b[];
uniform vec3 u_eye;
out vec3 f_world;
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
#if MODE == MODE_QUADRATIC
flat out vec3 f_b[4];          // b01, b32, b03, b12
#endif
void main() {
    vec3 p[4] = vec3[4](g_world[0], g_world[1], g_world[2], g_world[3]);
    vec3 g = cross(p[2] - p[0], p[3] - p[1]);
    bool agree = dot(g, g_normal[0] + g_normal[1] + g_normal[2] + g_normal[3]) >= 0.0;
    // strip 0 1 3 2 covers the quad; reversed (0 3 1 2) when the winding disagrees
    int strip[4] = agree ? int[4](0, 1, 3, 2) : int[4](0, 3, 1, 2);
    vec3 nrm = normalize(g);
    vec3 ex = p[1] - p[0];
    ex = normalize(ex - dot(ex, nrm) * nrm);
    vec3 ey = cross(nrm, ex);
    vec2 q[4];
    for (int k = 0; k < 4; ++k) q[k] = vec2(dot(p[k] - p[0], ex), dot(p[k] - p[0], ey));
#if MODE == MODE_FLAT
    vec3 face = agree ? nrm : -nrm;
#elif MODE == MODE_GOURAUD
    float side = dot(agree ? g : -g, u_eye - p[0]) >= 0.0 ? 1.0 : -1.0;
    vec3 v[4];
    for (int k = 0; k < 4; ++k) v[k] = shade(side * normalize(g_normal[k]), normalize(u_eye - p[k]));
#else
    vec3 v[4] = vec3[4](g_normal[0], g_normal[1], g_normal[2], g_normal[3]);
#endif
    for (int s = 0; s < 4; ++s) {
        int i = strip[s];
        f_world = p[i];
#if MODE == MODE_FLAT
        f_face = face;
#else
        f_plane = q[i];
        f_q12 = vec4(q[1], q[2]);
        f_q3 = q[3];
        for (int k = 0; k < 4; ++k) f_v[k] = v[k];
#endif
#if MODE == MODE_QUADRATIC
        // each corner's b is for its edge to the next corner; b is the same both ways
        f_b[0] = g_b[0];   // 0 -> 1
        f_b[1] = g_b[2];   // 2 -> 3, i.e. 3 -> 2
        f_b[2] = g_b[3];   // 3 -> 0, i.e. 0 -> 3
        f_b[3] = g_b[1];   // 1 -> 2
#elif MODE == MODE_GOURAUD
        for (int k = 0; k < 4; ++k) f_n[k] = g_normal[k];
#endif
        gl_Position = gl_in[i].gl_Position;
        EmitVertex();
    }
    EndPrimitive();
}
