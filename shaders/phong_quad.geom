#version 330 core
// Quads arrive as lines_adjacency (four corners, in face order) and leave as a two-triangle
// strip; the fragment shader recovers the bilinear parameters from the object-space
// position, so the quad is shaded as a quad, not as two triangles.
#include "interpolation.glsl"
#include "lighting.glsl"
layout(lines_adjacency) in;
layout(triangle_strip, max_vertices = 4) out;
in vec3 g_position[];
in vec3 g_normal[];
in vec3 g_edge[];
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform vec3 u_eye;
uniform int u_mode;
out vec3 f_world;
out vec3 f_weights;            // the object-space position, for the inverse bilinear map
flat out vec3 f_n[4];
flat out vec3 f_b[4];          // b01, b32, b03, b12
flat out vec3 f_color[4];
flat out vec3 f_face;
flat out float f_winding;
flat out vec3 f_q[4];          // corners in the quad's plane: (x, y, 0)
flat out vec3 f_axis[3];       // origin and the plane's x and y axes
void main() {
    vec3 p[4] = vec3[4](g_position[0], g_position[1], g_position[2], g_position[3]);
    vec3 g = cross(p[2] - p[0], p[3] - p[1]);
    vec3 nsum = g_normal[0] + g_normal[1] + g_normal[2] + g_normal[3];
    float winding = dot(g, nsum) < 0.0 ? -1.0 : 1.0;
    vec3 face = normalize(u_normal_matrix * (winding * g));
    vec3 nrm = normalize(g);
    vec3 ex = p[1] - p[0];
    ex = normalize(ex - dot(ex, nrm) * nrm);
    vec3 ey = cross(nrm, ex);
    vec3 b[4] = vec3[4](edge_b(g_normal[0], g_normal[1], g_edge[0]),       // 0 -> 1
                        edge_b(g_normal[3], g_normal[2], -g_edge[2]),      // 3 -> 2
                        edge_b(g_normal[0], g_normal[3], -g_edge[3]),      // 0 -> 3
                        edge_b(g_normal[1], g_normal[2], g_edge[1]));      // 1 -> 2
    vec3 color[4];
    if (u_mode == 1) {
        for (int i = 0; i < 4; ++i) {
            vec3 w = (u_model * vec4(p[i], 1.0)).xyz;
            color[i] = shade(normalize(u_normal_matrix * g_normal[i]), normalize(u_eye - w));
        }
    }
    int strip[4] = int[4](0, 1, 3, 2);
    for (int s = 0; s < 4; ++s) {
        int i = strip[s];
        f_world = (u_model * vec4(p[i], 1.0)).xyz;
        f_weights = p[i];
        for (int k = 0; k < 4; ++k) {
            f_n[k] = g_normal[k];
            f_b[k] = b[k];
            f_color[k] = color[k];
            vec3 d = p[k] - p[0];
            f_q[k] = vec3(dot(d, ex), dot(d, ey), 0.0);
        }
        f_axis[0] = p[0];
        f_axis[1] = ex;
        f_axis[2] = ey;
        f_face = face;
        f_winding = winding;
        gl_Position = u_mvp * vec4(p[i], 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
