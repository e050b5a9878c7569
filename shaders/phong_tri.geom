#version 330 core
// Triangles: computes the edge quadratics' b vectors once per primitive (object space,
// from the uploaded edge vectors) and hands them, flat, to every fragment together with
// the corner normals and barycentric coordinates.
#include "interpolation.glsl"
#include "lighting.glsl"
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 g_position[];
in vec3 g_normal[];
in vec3 g_edge[];
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform vec3 u_eye;
uniform int u_mode;
out vec3 f_world;
out vec3 f_weights;            // barycentric coordinates
flat out vec3 f_n[4];          // corner normals (object space)
flat out vec3 f_b[4];          // b01, b12, b20
flat out vec3 f_color[4];      // gouraud: the lit corners
flat out vec3 f_face;          // flat: the face normal, world space
flat out float f_winding;      // +1 where the winding agrees with the normals
void main() {
    vec3 g = cross(g_position[1] - g_position[0], g_position[2] - g_position[0]);
    vec3 nsum = g_normal[0] + g_normal[1] + g_normal[2];
    float winding = dot(g, nsum) < 0.0 ? -1.0 : 1.0;
    vec3 face = normalize(u_normal_matrix * (winding * g));
    vec3 b[3] = vec3[3](edge_b(g_normal[0], g_normal[1], g_edge[0]),
                        edge_b(g_normal[1], g_normal[2], g_edge[1]),
                        edge_b(g_normal[2], g_normal[0], g_edge[2]));
    vec3 color[3];
    if (u_mode == 1) {
        for (int i = 0; i < 3; ++i) {
            vec3 w = (u_model * vec4(g_position[i], 1.0)).xyz;
            color[i] = shade(normalize(u_normal_matrix * g_normal[i]), normalize(u_eye - w));
        }
    }
    for (int i = 0; i < 3; ++i) {
        f_world = (u_model * vec4(g_position[i], 1.0)).xyz;
        f_weights = vec3(i == 0, i == 1, i == 2);
        for (int k = 0; k < 3; ++k) {
            f_n[k] = g_normal[k];
            f_b[k] = b[k];
            f_color[k] = color[k];
        }
        f_n[3] = vec3(0.0);
        f_b[3] = vec3(0.0);
        f_color[3] = vec3(0.0);
        f_face = face;
        f_winding = winding;
        gl_Position = u_mvp * vec4(g_position[i], 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
