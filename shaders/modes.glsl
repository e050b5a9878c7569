// Shading modes; the program for each mode is compiled with `#define MODE <n>`, so each
// mode interpolates only what it needs (app/render/renderer.py).
#define MODE_FLAT 0
#define MODE_GOURAUD 1
#define MODE_LINEAR 2
#define MODE_QUADRATIC 3
