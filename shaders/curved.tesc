#version 410 core
// --geometry curved: one patch per triangle (3 corners) or quad (QUAD, 4 corners). Each
// edge is cut into about one segment per SEGMENT_PX pixels of the projected length of its
// cubic's control polygon (not of its chord: an edge seen end-on at the silhouette is short
// on the screen, but its bulge is not), at most gl_MaxTessGenLevel. The level of an edge
// depends only on its two end points and normals, computed in a fixed order of the ends
// (curved.glsl), so the two faces of an edge cut it alike. The interior takes the finest of
// its edges.
#include "curved.glsl"
#if QUAD
layout(vertices = 4) out;
#else
layout(vertices = 3) out;
#endif
in vec3 c_position[];
in vec3 c_normal[];
out vec3 e_position[];
out vec3 e_normal[];
uniform vec2 u_viewport;      // pixels
uniform mat4 u_mvp;
const float SEGMENT_PX = 8.0;

vec2 to_pixels(vec4 clip) { return (clip.xy / clip.w) * 0.5 * u_viewport; }

float edge_level(int i, int j) {
    vec3 p0 = c_position[i], p1 = c_position[j], n0 = normalize(c_normal[i]), n1 = normalize(c_normal[j]);
    if (before(p1, p0)) {
        vec3 t = p0; p0 = p1; p1 = t;
        t = n0; n0 = n1; n1 = t;
    }
    vec4 c[4] = vec4[4](u_mvp * vec4(p0, 1.0), u_mvp * vec4(edge_control(p0, n0, p1), 1.0),
                        u_mvp * vec4(edge_control(p1, n1, p0), 1.0), u_mvp * vec4(p1, 1.0));
    float level = 0.0;
    for (int k = 0; k < 3; ++k) {
        if (c[k].w <= 1e-6 || c[k + 1].w <= 1e-6) return 16.0;  // behind the eye: no screen length to go by
        level += length(to_pixels(c[k + 1]) - to_pixels(c[k]));
    }
    return clamp(ceil(level / SEGMENT_PX), 1.0, float(gl_MaxTessGenLevel));
}

void main() {
    e_position[gl_InvocationID] = c_position[gl_InvocationID];
    e_normal[gl_InvocationID] = normalize(c_normal[gl_InvocationID]);
    if (gl_InvocationID == 0) {
#if QUAD
        // outer 0: u = 0 (corners 0 3); 1: v = 0 (0 1); 2: u = 1 (1 2); 3: v = 1 (3 2)
        float l0 = edge_level(0, 3), l1 = edge_level(0, 1), l2 = edge_level(1, 2), l3 = edge_level(3, 2);
        gl_TessLevelOuter[0] = l0;
        gl_TessLevelOuter[1] = l1;
        gl_TessLevelOuter[2] = l2;
        gl_TessLevelOuter[3] = l3;
        gl_TessLevelInner[0] = max(l1, l3);
        gl_TessLevelInner[1] = max(l0, l2);
#else
        // outer i: the edge opposite corner i
        float l0 = edge_level(1, 2), l1 = edge_level(2, 0), l2 = edge_level(0, 1);
        gl_TessLevelOuter[0] = l0;
        gl_TessLevelOuter[1] = l1;
        gl_TessLevelOuter[2] = l2;
        gl_TessLevelInner[0] = max(max(l0, l1), l2);
#endif
    }
}
