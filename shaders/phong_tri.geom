#version 330 core
// Triangles: gathers each corner's edge quadratic (b01, b12, b20) and hands them, flat, to
// every fragment with the barycentric coordinates; the linear part of the normal is left
// to the rasterizer. The triangle is emitted in the winding that agrees with its normals,
// so gl_FrontFacing tells the fragment shader which side of the surface it sees.
#include "modes.glsl"
#include "lighting.glsl"
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 g_world[];
in vec3 g_normal[];
in vec3 g_b[];
uniform vec3 u_eye;
out vec3 f_world;
#if MODE == MODE_FLAT
flat out vec3 f_face;
#else
out vec3 f_normal;             // world space, interpolated linearly by the rasterizer
#endif
#if MODE == MODE_GOURAUD
out vec3 f_color;
#endif
#if MODE == MODE_QUADRATIC
out vec2 f_lambda;             // barycentric coordinates of corners 1 and 2
flat out vec3 f_b[3];          // b01, b12, b20
#endif
void main() {
    vec3 g = cross(g_world[1] - g_world[0], g_world[2] - g_world[0]);
    bool agree = dot(g, g_normal[0] + g_normal[1] + g_normal[2]) >= 0.0;
    int order[3] = agree ? int[3](0, 1, 2) : int[3](0, 2, 1);
#if MODE == MODE_FLAT
    vec3 face = normalize(agree ? g : -g);
#elif MODE == MODE_GOURAUD
    // light the corners on the side of the surface that faces the camera
    float side = dot(agree ? g : -g, u_eye - g_world[0]) >= 0.0 ? 1.0 : -1.0;
#endif
    for (int s = 0; s < 3; ++s) {
        int i = order[s];
        f_world = g_world[i];
#if MODE == MODE_FLAT
        f_face = face;
#else
        f_normal = g_normal[i];
#endif
#if MODE == MODE_GOURAUD
        f_color = shade(side * normalize(g_normal[i]), normalize(u_eye - g_world[i]));
#endif
#if MODE == MODE_QUADRATIC
        f_lambda = vec2(i == 1, i == 2);
        f_b[0] = g_b[0];
        f_b[1] = g_b[1];
        f_b[2] = g_b[2];
#endif
        gl_Position = gl_in[i].gl_Position;
        EmitVertex();
    }
    EndPrimitive();
}
