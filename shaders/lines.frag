#version 330 core
uniform vec3 u_color;
layout(location = 0) out vec4 out_beauty;
layout(location = 1) out vec4 out_normal;
layout(location = 2) out vec4 out_position;
void main() {
    out_beauty = vec4(u_color, 1.0);
    out_normal = vec4(0.0);
    out_position = vec4(0.0);
}
