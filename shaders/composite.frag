#version 330 core
// The viewer's display: one render, a split view (left | right at u_split), or the angle
// between the two renders' normals as a colour map; all over the background colour.
// Beauty textures hold colour premultiplied by coverage (MSAA resolve of a cleared target).
in vec2 f_uv;
uniform sampler2D u_left;          // beauty
uniform sampler2D u_right;
uniform sampler2D u_left_normal;
uniform sampler2D u_right_normal;
uniform int u_display;             // 0 single (left), 1 split, 2 normal difference
uniform float u_split;             // divider, fraction of the width
uniform float u_divider_px;        // half width of the divider line, in texture coordinates
uniform float u_max_angle;         // degrees at the top of the colour map
uniform vec3 u_background;
out vec4 out_color;

vec3 colormap(float t) {           // black - purple - orange - pale yellow
    t = clamp(t, 0.0, 1.0);
    vec3 a = vec3(0.0), b = vec3(0.45, 0.1, 0.55), c = vec3(0.95, 0.45, 0.1), d = vec3(1.0, 0.95, 0.6);
    return t < 0.33 ? mix(a, b, t / 0.33) : (t < 0.66 ? mix(b, c, (t - 0.33) / 0.33) : mix(c, d, (t - 0.66) / 0.34));
}

void main() {
    vec4 c;
    if (u_display == 2) {
        vec3 a = texture(u_left_normal, f_uv).xyz, b = texture(u_right_normal, f_uv).xyz;
        float la = length(a), lb = length(b);
        float cover = texture(u_left, f_uv).a;
        float angle = (la > 0.0 && lb > 0.0) ? degrees(acos(clamp(dot(a / la, b / lb), -1.0, 1.0))) : 0.0;
        c = vec4(colormap(angle / u_max_angle) * cover, cover);
    } else if (u_display == 1 && f_uv.x >= u_split) {
        c = texture(u_right, f_uv);
    } else {
        c = texture(u_left, f_uv);
    }
    vec3 rgb = c.rgb + (1.0 - c.a) * u_background;
    if (u_display == 1 && abs(f_uv.x - u_split) < u_divider_px) rgb = vec3(0.9);
    out_color = vec4(rgb, 1.0);
}
