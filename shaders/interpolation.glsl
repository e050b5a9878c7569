// Normal interpolation: the paper's edge quadratic (section 4.2) and the triangle and
// quad fields built from it. app/interpolation.py is the CPU reference of these formulas.

// edge_b: b = 3 ((n0 + n1) . d / d^2) d, the s^2 coefficient of n(s) = n0 + a s + b s^2
// along an edge with end normals n0, n1 and edge vector d = p1 - p0 (object space).
vec3 edge_b(vec3 n0, vec3 n1, vec3 d) {
    float d2 = dot(d, d);
    return d2 > 0.0 ? (3.0 * dot(n0 + n1, d) / d2) * d : vec3(0.0);
}

// PN triangles (Vlachos et al. 2001): the mid-edge normal h = unit(n0 + n1 - v d),
// v = 2 d.(n0 + n1) / d^2, enters the Bezier field sum l_i^2 n_i + 2 sum l_i l_j h_ij,
// which is sum l_i n_i - sum l_i l_j (n_i + n_j - 2 h_ij): the paper's form with this b.
vec3 edge_b_pn(vec3 n0, vec3 n1, vec3 d) {
    float d2 = dot(d, d);
    vec3 s = n0 + n1;
    vec3 h = s - (d2 > 0.0 ? 2.0 * dot(d, s) / d2 : 0.0) * d;
    float len = length(h);
    return s - (len > 0.0 ? 2.0 / len : 0.0) * h;
}

// The s^2 bulge of the current MODE's edge curve (MODE_PN: PN triangles; otherwise the paper's).
vec3 edge_bulge(vec3 n0, vec3 n1, vec3 d) {
#if defined(MODE) && MODE == MODE_PN
    return edge_b_pn(n0, n1, d);
#else
    return edge_b(n0, n1, d);
#endif
}

// Triangle: N(l) = sum l_i n_i - sum_{i<j} l_i l_j b_ij, the unique quadratic field whose
// restriction to each edge is that edge's quadratic. linear: the first sum only.
vec3 triangle_normal(vec3 l, vec3 n0, vec3 n1, vec3 n2, vec3 b01, vec3 b12, vec3 b20, bool quadratic) {
    vec3 n = l.x * n0 + l.y * n1 + l.z * n2;
    if (quadratic) {
        n -= (l.x * l.y) * b01 + (l.y * l.z) * b12 + (l.z * l.x) * b20;
    }
    return n;
}

// Quad p0 p1 p2 p3 at (u, v) = (0,0) (1,0) (1,1) (0,1): bilinear normals (linear), minus the
// edge quadratics' bulges blended Coons-style (quadratic).
vec3 quad_normal(vec2 uv, vec3 n0, vec3 n1, vec3 n2, vec3 n3,
                 vec3 b01, vec3 b32, vec3 b03, vec3 b12, bool quadratic) {
    float u = uv.x, v = uv.y;
    vec3 n = mix(mix(n0, n1, u), mix(n3, n2, u), v);
    if (quadratic) {
        n -= (u * (1.0 - u)) * mix(b01, b32, v) + (v * (1.0 - v)) * mix(b03, b12, u);
    }
    return n;
}

float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// (u, v) of h = x - q0 for a given v, from the better-conditioned coordinate.
vec2 bilinear_u(float v, vec2 h, vec2 e, vec2 f, vec2 g) {
    vec2 den = e + g * v;
    float u = abs(den.x) > abs(den.y) ? (h.x - f.x * v) / den.x : (h.y - f.y * v) / den.y;
    return vec2(u, v);
}

// How far (u, v) lies outside the unit square (0 inside).
float outside_unit(vec2 uv) {
    vec2 d = max(-uv, uv - 1.0);
    return max(max(d.x, d.y), 0.0);
}

// Inverse bilinear map of a point x in the plane of quad q0 q1 q2 q3 (2D coordinates).
// The quadratic in v has two roots; the one whose (u, v), not just v, lies in (or nearest
// to) the unit square is the point's. (Choosing by v alone took the other root on strongly
// tapered quads, where both roots' v lie in [0, 1]: on Suzanne, pixels along an edge of a
// quad got u = 2.3, clamped to the far corner's normal, isolated dots in issue 10.)
vec2 inverse_bilinear(vec2 x, vec2 q0, vec2 q1, vec2 q2, vec2 q3) {
    vec2 e = q1 - q0, f = q3 - q0, g = q0 - q1 + q2 - q3, h = x - q0;
    float k2 = cross2(g, f);
    float k1 = cross2(e, f) + cross2(h, g);
    float k0 = cross2(h, e);
    if (abs(k2) < 1e-6 * abs(cross2(e, f))) {
        return bilinear_u(-k0 / k1, h, e, f, g);  // a parallelogram: the map is affine
    }
    float disc = sqrt(max(k1 * k1 - 4.0 * k0 * k2, 0.0));
    vec2 a = bilinear_u((-k1 - disc) / (2.0 * k2), h, e, f, g);
    vec2 b = bilinear_u((-k1 + disc) / (2.0 * k2), h, e, f, g);
    return outside_unit(b) < outside_unit(a) ? b : a;
}
