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
flat out vec3 f_b01;
flat out vec3 f_b12;
flat out vec3 f_b20;
#endif
void emit(int i, vec3 face_or_side) {
    f_world = g_world[i];
#if MODE == MODE_FLAT
    f_face = face_or_side;
#else
    f_normal = g_normal[i];
#endif
#if MODE == MODE_GOURAUD
    f_color = shade(face_or_side.x * normalize(g_normal[i]), normalize(u_eye - g_world[i]));
#endif
#if MODE == MODE_QUADRATIC
    f_lambda = vec2(i == 1, i == 2);
    f_b01 = g_b[0];
    f_b12 = g_b[1];
    f_b20 = g_b[2];
#endif
    gl_Position = gl_in[i].gl_Position;
    EmitVertex();
}

void main() {
    vec3 g = cross(g_world[1] - g_world[0], g_world[2] - g_world[0]);
    bool agree = dot(g, g_normal[0] + g_normal[1] + g_normal[2]) >= 0.0;
#if MODE == MODE_FLAT
    vec3 extra = normalize(agree ? g : -g);
#elif MODE == MODE_GOURAUD
    // light the corners on the side of the surface that faces the camera
    vec3 extra = vec3(dot(agree ? g : -g, u_eye - g_world[0]) >= 0.0 ? 1.0 : -1.0);
#else
    vec3 extra = vec3(0.0);
#endif
    // constant indices in each branch: no indirect addressing of the inputs
    if (agree) {
        emit(0, extra);
        emit(1, extra);
        emit(2, extra);
    } else {
        emit(0, extra);
        emit(2, extra);
        emit(1, extra);
    }
    EndPrimitive();
}
