// What the triangle geometry shaders (phong_tri.geom, phong_pair.geom) take from
// phong.vert and hand to phong.frag for one MODE.
in vec3 g_world[];
in vec3 g_normal[];            // object space
in vec3 g_edge[];              // object space, each corner's edge vector
uniform mat3 u_normal_matrix;
uniform vec3 u_eye;
out vec3 f_world;
#if MODE == MODE_FLAT
flat out vec3 f_face;          // at each triangle's provoking (last) vertex
#else
out vec3 f_normal;             // world space, interpolated linearly by the rasterizer
#endif
#if MODE == MODE_GOURAUD
out vec3 f_color;
#endif
#if CURVED
out vec2 f_lambda;             // barycentric coordinates of corners 1 and 2
out vec3 f_v1;                 // l0 b01 + l2 b12
out vec3 f_v2;                 // l0 b20
#endif
#include "texcoord_io.glsl"
