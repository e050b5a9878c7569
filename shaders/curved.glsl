// The curved geometry of --geometry curved (issue 14); app/curved.py is its CPU reference.
// Along an edge p0 -> p1 with unit end normals n0, n1: the cubic Bezier p0 c1 c2 p1 with
// c1 = (2 p0 + p1 - w01 n0) / 3, w01 = (p1 - p0) . n0 (and c2 alike from p1), the PN
// triangles' edge (Vlachos et al. 2001): through both end points, perpendicular to the end
// normals, the same curve both ways along the edge.
vec3 edge_control(vec3 p0, vec3 n0, vec3 p1) {
    return (2.0 * p0 + p1 - dot(p1 - p0, n0) * n0) / 3.0;
}

vec3 cubic(vec3 p0, vec3 c1, vec3 c2, vec3 p1, float s) {
    float t = 1.0 - s;
    return (t * t * t) * p0 + (3.0 * t * t * s) * c1 + (3.0 * t * s * s) * c2 + (s * s * s) * p1;
}

// A fixed order of positions (lexicographic), so both faces of an edge start it at the
// same end.
bool before(vec3 a, vec3 b) {
    return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z)));
}

// The edge cubic p0 -> p1 at s, evaluated the same way from either face of the edge: from
// the end that comes first (before), so that both faces compute the same floats and the
// shared edge has no cracks.
vec3 edge_point(vec3 p0, vec3 n0, vec3 p1, vec3 n1, float s) {
    if (before(p1, p0)) return cubic(p1, edge_control(p1, n1, p0), edge_control(p0, n0, p1), p0, 1.0 - s);
    return cubic(p0, edge_control(p0, n0, p1), edge_control(p1, n1, p0), p1, s);
}
