#version 330 core
// Triangles. Computes the three edge quadratics' b vectors once per primitive (object
// space, from the uploaded edge vectors) and hands them, flat, to the fragments, with the
// barycentric coordinates; the linear part of the normal is left to the rasterizer.
// The triangle is emitted in the winding that agrees with its normals, so gl_FrontFacing
// tells the fragment shader which side of the surface it sees.
#include "modes.glsl"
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
out vec3 f_world;
#if MODE == MODE_FLAT
flat out vec3 f_face;
#else
out vec3 f_normal;             // object space, interpolated linearly by the rasterizer
#endif
#if MODE == MODE_GOURAUD
out vec3 f_color;
#endif
#if MODE == MODE_QUADRATIC
out vec2 f_lambda;             // barycentric coordinates of corners 1 and 2
flat out vec3 f_b[3];          // b01, b12, b20
#endif
void main() {
    vec3 g = cross(g_position[1] - g_position[0], g_position[2] - g_position[0]);
    bool agree = dot(g, g_normal[0] + g_normal[1] + g_normal[2]) >= 0.0;
    int order[3] = agree ? int[3](0, 1, 2) : int[3](0, 2, 1);
#if MODE == MODE_FLAT
    vec3 face = normalize(u_normal_matrix * (agree ? g : -g));
#elif MODE == MODE_GOURAUD
    // light the corners on the side of the surface that faces the camera
    vec3 w0 = (u_model * vec4(g_position[0], 1.0)).xyz;
    float side = dot(u_normal_matrix * (agree ? g : -g), u_eye - w0) >= 0.0 ? 1.0 : -1.0;
#elif MODE == MODE_QUADRATIC
    vec3 b[3] = vec3[3](edge_b(g_normal[0], g_normal[1], g_edge[0]),
                        edge_b(g_normal[1], g_normal[2], g_edge[1]),
                        edge_b(g_normal[2], g_normal[0], g_edge[2]));
#endif
    for (int s = 0; s < 3; ++s) {
        int i = order[s];
        vec3 world = (u_model * vec4(g_position[i], 1.0)).xyz;
        f_world = world;
#if MODE == MODE_FLAT
        f_face = face;
#else
        f_normal = g_normal[i];
#endif
#if MODE == MODE_GOURAUD
        f_color = shade(side * normalize(u_normal_matrix * g_normal[i]), normalize(u_eye - world));
#endif
#if MODE == MODE_QUADRATIC
        f_lambda = vec2(i == 1, i == 2);
        f_b[0] = b[0];
        f_b[1] = b[1];
        f_b[2] = b[2];
#endif
        gl_Position = u_mvp * vec4(g_position[i], 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
