// The images a program writes (its AOVs). The renderer defines OUT_BEAUTY, OUT_NORMAL and
// OUT_POSITION as the attachment each goes to, and only for those its target has, so a
// render of one image allocates and resolves one, and what no output needs is not
// computed. Each carries the fragment's coverage in its alpha channel.
#ifdef OUT_BEAUTY
layout(location = OUT_BEAUTY) out vec4 out_beauty;    // display-encoded colour
#endif
#ifdef OUT_NORMAL
layout(location = OUT_NORMAL) out vec4 out_normal;    // world space, unit, oriented like the mesh
#endif
#ifdef OUT_POSITION
layout(location = OUT_POSITION) out vec4 out_position;  // object space (the renderer maps it to world)
#endif

void write_outputs(vec3 color, vec3 n, vec3 object_position) {
#ifdef OUT_BEAUTY
    out_beauty = encode(color);
#endif
#ifdef OUT_NORMAL
    out_normal = vec4(n, 1.0);
#endif
#ifdef OUT_POSITION
    out_position = vec4(object_position, 1.0);
#endif
}
