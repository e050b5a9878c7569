// The texture coordinate through a geometry shader (shaders/texture.glsl): with TEXTURED,
// PASS_UV(i) hands corner i's coordinate to the fragment; without it, nothing.
#ifdef TEXTURED
in vec2 g_uv[];
out vec2 f_uv;
#define PASS_UV(i) f_uv = g_uv[i]
#else
#define PASS_UV(i)
#endif
