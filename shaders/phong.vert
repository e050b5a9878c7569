#version 330 core
// Per corner: the transforms, and the b of the edge quadratic along this corner's edge to
// the next corner of its primitive, b = 3 ((n0 + n1) . D / D^2) D, computed in object space
// from the uploaded edge vector D and the two corner normals.
//
// The normal matrix is linear, so transforming n_i and b here and interpolating in world
// space gives exactly the normal matrix applied to the object-space interpolant.
#include "modes.glsl"
#include "interpolation.glsl"
in vec3 in_position;
in vec3 in_normal;
in vec3 in_edge;          // object space: the next corner's position minus this one's
in vec3 in_next_normal;   // the next corner's normal
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
out vec3 g_world;
out vec3 g_normal;        // world space
out vec3 g_b;             // world space, for the edge to the next corner
void main() {
    g_world = (u_model * vec4(in_position, 1.0)).xyz;
    g_normal = u_normal_matrix * in_normal;
#if MODE == MODE_QUADRATIC
    g_b = u_normal_matrix * edge_b(in_normal, in_next_normal, in_edge);
#else
    g_b = vec3(0.0);  // only the quadratic mode needs the edge quadratics
#endif
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
