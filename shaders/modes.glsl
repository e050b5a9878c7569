// Shading modes; the program for each mode is compiled with `#define MODE <n>`, so each
// mode interpolates only what it needs (app/render/renderer.py).
#define MODE_FLAT 0
#define MODE_GOURAUD 1
#define MODE_LINEAR 2
#define MODE_QUADRATIC 3
#define MODE_PN 4
// the curved modes: the linear field minus sum l_i l_j b_ij, with the paper's b (quadratic)
// or with b = n_i + n_j - 2 h_ij from PN triangles' mid-edge normals (pn; edge_bulge)
#if MODE == MODE_QUADRATIC || MODE == MODE_PN
#define CURVED 1
#else
#define CURVED 0
#endif
