"""The edge table of a polygon soup and the good-neighbour rule (section 3.1).

An edge is an unordered vertex pair; each corner c owns the *corner-edge* from its vertex
to the vertex of the next corner of its face. Corner-edges whose two ends are the same
vertex (repeated vertices in welded or degenerate faces) belong to no edge.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.mesh import PolygonMesh


@dataclass
class EdgeTable:
    """Every edge of the mesh and the corner-edges that use it.

    Attributes
    ----------
    corner_edge : (C,) int64, edge of the corner-edge starting at corner c, -1 if none
    corner_forward : (C,) bool, the corner-edge runs from the lower to the higher vertex
    edge_vertices : (E, 2) int64, (lower, higher) vertex index
    uses : (E,) int64, number of corner-edges on each edge
    use_corners : (U,) int64, corners grouped by edge (edge e owns
        ``use_corners[use_start[e]:use_start[e + 1]]``)
    use_start : (E + 1,) int64
    """

    corner_edge: np.ndarray
    corner_forward: np.ndarray
    edge_vertices: np.ndarray
    uses: np.ndarray
    use_corners: np.ndarray
    use_start: np.ndarray

    @property
    def n_edges(self) -> int:
        return len(self.uses)


def edge_table(mesh: PolygonMesh) -> EdgeTable:
    """Sort the corner-edges by their unordered vertex pair: O(C log C), one argsort."""
    a = mesh.corner_vertices
    b = a[mesh.corner_next]
    lo = np.minimum(a, b)
    hi = np.maximum(a, b)
    valid = a != b
    key = lo * np.int64(max(mesh.n_vertices, 1)) + hi  # (C,) int64
    valid_corners = np.flatnonzero(valid)
    order = valid_corners[np.argsort(key[valid_corners])]  # (U,)
    sorted_key = key[order]
    new_edge = np.empty(len(order), dtype=bool)
    new_edge[:1] = True
    np.not_equal(sorted_key[1:], sorted_key[:-1], out=new_edge[1:])
    starts = np.flatnonzero(new_edge)
    edge_of_use = np.cumsum(new_edge) - 1
    corner_edge = np.full(mesh.n_corners, -1, dtype=np.int64)
    corner_edge[order] = edge_of_use
    use_start = np.append(starts, len(order)).astype(np.int64)
    firsts = order[starts]
    edge_vertices = np.stack([lo[firsts], hi[firsts]], axis=1)
    return EdgeTable(
        corner_edge=corner_edge,
        corner_forward=a < b,
        edge_vertices=edge_vertices,
        uses=np.diff(use_start),
        use_corners=order,
        use_start=use_start,
    )


def pair_key(f1: np.ndarray, f2: np.ndarray, n_faces: int) -> np.ndarray:
    """An int64 key of the unordered face pair {f1, f2}."""
    return np.minimum(f1, f2) * np.int64(n_faces) + np.maximum(f1, f2)


def two_use_edges(mesh: PolygonMesh, edges: EdgeTable):
    """Edges with exactly two corner-edges, and those two corners.

    Returns
    -------
    edge : (M,) int64; c1, c2 : (M,) int64, the two corners (c1 < c2)
    """
    edge = np.flatnonzero(edges.uses == 2)
    s = edges.use_start[edge]
    u, w = edges.use_corners[s], edges.use_corners[s + 1]
    return edge, np.minimum(u, w), np.maximum(u, w)


def good_neighbour_edges(mesh: PolygonMesh, edges: EdgeTable):
    """The good-neighbour rule, once: f1 and f2 are good neighbours across edge e when

    * e is used by exactly two corner-edges (no third face uses it), and
    * those belong to two different faces, and
    * f1 and f2 share no other edge (two faces that share two edges "loop back").

    Returns
    -------
    edge : (G,) int64, the good edges; c1, c2 : (G,) int64, their two corner-edges
    """
    edge, c1, c2 = two_use_edges(mesh, edges)
    cf = mesh.corner_face
    f1, f2 = cf[c1], cf[c2]
    keep = f1 != f2
    edge, c1, c2, f1, f2 = edge[keep], c1[keep], c2[keep], f1[keep], f2[keep]

    # Two faces that share two 2-use edges: their pair key appears twice.
    key = pair_key(f1, f2, mesh.n_faces)
    order = np.argsort(key)
    ks = key[order]
    dup_sorted = np.zeros(len(ks), dtype=bool)
    same = ks[1:] == ks[:-1]
    dup_sorted[1:] |= same
    dup_sorted[:-1] |= same
    shares_other = np.empty(len(ks), dtype=bool)
    shares_other[order] = dup_sorted

    # Two faces that share a 2-use edge and an edge with three or more uses: rare (both
    # faces touch a non-manifold edge), so only those candidates are checked, by lookup.
    multi = np.flatnonzero(edges.uses >= 3)
    if len(multi):
        use_edge = np.repeat(multi, edges.uses[multi])
        idx = concat_ranges(edges.use_start[multi], edges.uses[multi])
        use_face = cf[edges.use_corners[idx]]
        touches = np.zeros(mesh.n_faces, dtype=bool)
        touches[use_face] = True
        n_e = np.int64(max(edges.n_edges, 1))
        incidence = np.unique(use_face * n_e + use_edge)  # (face, multi-edge) pairs
        cand = np.flatnonzero(touches[f1] & touches[f2])
        if len(cand):
            # every corner-edge of f1 that lies on a multi-edge: does f2 use it too?
            off = mesh.face_offsets
            cand_f1 = f1[cand]
            corner = concat_ranges(off[cand_f1], off[cand_f1 + 1] - off[cand_f1])
            owner = np.repeat(cand, off[cand_f1 + 1] - off[cand_f1])
            e = edges.corner_edge[corner]
            on_multi = e >= 0
            on_multi[on_multi] = edges.uses[e[on_multi]] >= 3
            q = f2[owner[on_multi]] * n_e + e[on_multi]
            pos = np.searchsorted(incidence, q)
            hit = incidence[np.minimum(pos, len(incidence) - 1)] == q
            shares_other[owner[on_multi][hit]] = True

    good = ~shares_other
    return edge[good], c1[good], c2[good]


def concat_ranges(starts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Concatenate arange(s, s + n) for each (s, n): (sum(counts),) int64."""
    counts = np.asarray(counts, dtype=np.int64)
    total = int(counts.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    ends = np.cumsum(counts)
    out = np.ones(total, dtype=np.int64)
    nz = counts > 0
    starts_nz = np.asarray(starts, dtype=np.int64)[nz]
    first = (ends - counts)[nz]
    out[first[0]] = starts_nz[0]
    if len(first) > 1:
        out[first[1:]] = starts_nz[1:] - (starts_nz[:-1] + counts[nz][:-1] - 1)
    return np.cumsum(out)
