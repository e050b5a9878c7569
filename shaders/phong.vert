#version 330 core
// Per corner: the transforms, and what the geometry shader needs for the edge quadratics:
// the corner's normal and its edge vector (to the next corner of its primitive), both in
// object space. The geometry shader forms b = 3 ((n0 + n1) . D / D^2) D there and sends
// normals and b through the normal matrix: it is linear, so interpolating in world space
// gives exactly the normal matrix applied to the object-space interpolant.
in vec3 in_position;
in vec3 in_normal;
in vec3 in_edge;          // object space: the next corner's position minus this one's
uniform mat4 u_mvp;
uniform mat4 u_model;
out vec3 g_world;
out vec3 g_normal;        // object space
out vec3 g_edge;          // object space
#ifdef TEXTURED
in vec2 in_uv;            // the corner's texture coordinate (shaders/texture.glsl)
out vec2 g_uv;
#endif
void main() {
    g_world = (u_model * vec4(in_position, 1.0)).xyz;
    g_normal = in_normal;
    g_edge = in_edge;     // unused (and dropped by the linker) but in the quadratic mode
#ifdef TEXTURED
    g_uv = in_uv;
#endif
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
