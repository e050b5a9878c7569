#version 330 core
// Pass-through to the geometry shader: per-corner object-space position, normal and the
// edge vector from this corner to the next corner of its face.
in vec3 in_position;
in vec3 in_normal;
in vec3 in_edge;
out vec3 g_position;
out vec3 g_normal;
out vec3 g_edge;
void main() {
    g_position = in_position;
    g_normal = in_normal;
    g_edge = in_edge;
}
