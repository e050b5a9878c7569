"""Pass 3: fans and corner normals (the paper's ``VertexNormal``, section 3.3).

For face f and its vertex v, the *fan* of the corner (f, v) is the set of faces around v,
of f's class, reachable from f by crossing edges (v, w) that exactly two corner-edges of
that class use (the paper's OK-segment: no third face of the candidate list shares the
edge). Smoothing restrictions (crease angle, materials, groups, smoothing groups) also stop
the walk, without changing the classes. Each fan gets one normal, so a vertex gets one
normal per fan: figures 2(a) and 2(b).

Across a fan edge the two faces' normals are oriented against each other by the edge's
parity, not by the class orientation, so fans of non-orientable classes (the paper's
remark (2) on Moebius strips) average correctly too. The corner normals are the weighted
mean of the fan's face normals.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np
from numba import njit

from app.mesh import SMOOTH_OFF, PolygonMesh
from app.normals.classes import Classes
from app.normals.edges import EdgeTable, concat_ranges, two_use_edges
from app.normals.face_normals import FaceNormals
from app.normals.signed_union import signed_components

#: The normal a corner gets when neither its fan nor its face has one (a fan of degenerate
#: faces only): +Z, as Blender does for zero-area faces.
FALLBACK_NORMAL = np.array([0.0, 0.0, 1.0])


class Weights(str, Enum):
    """How face normals are weighted in a fan's mean."""

    UNIFORM = "uniform"  #: 1/k, the paper's weights
    AREA = "area"  #: face area
    ANGLE = "angle"  #: interior angle of the face at the vertex (default)


@dataclass
class Fans:
    """Result of pass 3.

    Attributes
    ----------
    corner_normal : (C, 3) float64, unit normal of each corner, oriented like its face
        after pass 2 (``face_sign``), never NaN
    corner_output : (C,) int64, output vertex of each corner: corners of one fan with the
        same normal share one; numbered 0 .. n_output - 1
    n_output : int, number of output vertices (position + normal pairs)
    n_fans : int
    nonorientable_fans : int, fans around a vertex with an odd cycle: their corners take
        their own face's normal
    fallback_corners : int, corners whose fan mean was zero or faced away from the corner's
        own face; they take the face normal (or FALLBACK_NORMAL for a degenerate face)
    """

    corner_normal: np.ndarray
    corner_output: np.ndarray
    n_output: int
    n_fans: int
    nonorientable_fans: int
    fallback_corners: int


def fan_edges(mesh: PolygonMesh, edges: EdgeTable, face_class: np.ndarray):
    """Corner-edge pairs (c1, c2) on edges that exactly two faces of one class use.

    Returns (c1, c2), each (M,) int64.
    """
    cf = mesh.corner_face
    _, c1, c2 = two_use_edges(mesh, edges)
    keep = (face_class[cf[c1]] == face_class[cf[c2]]) & (cf[c1] != cf[c2])
    c1, c2 = c1[keep], c2[keep]

    multi = np.flatnonzero(edges.uses >= 3)
    if len(multi):
        idx = concat_ranges(edges.use_start[multi], edges.uses[multi])
        corner = edges.use_corners[idx]
        e = np.repeat(multi, edges.uses[multi])
        key = e * np.int64(len(face_class) + 1) + face_class[cf[corner]]
        order = np.argsort(key, kind="stable")
        ks, corner = key[order], corner[order]
        new = np.ones(len(ks), dtype=bool)
        new[1:] = ks[1:] != ks[:-1]
        start = np.flatnonzero(new)
        size = np.diff(np.append(start, len(ks)))
        pair = start[size == 2]
        m1, m2 = corner[pair], corner[pair + 1]
        distinct = cf[m1] != cf[m2]
        c1 = np.concatenate([c1, m1[distinct]])
        c2 = np.concatenate([c2, m2[distinct]])
    return c1, c2


def smooth_across(
    mesh: PolygonMesh,
    edges: EdgeTable,
    fn: FaceNormals,
    c1: np.ndarray,
    c2: np.ndarray,
    crease_deg: float | None,
) -> np.ndarray:
    """(M,) bool: may normals be averaged across the edge shared by corner-edges c1, c2?

    No across a material, group or smoothing-group boundary, next to a flat face
    (``s off``), or where the faces, oriented against each other through the edge, meet at
    a dihedral angle above ``crease_deg``. Degenerate faces have no normal and no crease.
    """
    f1, f2 = mesh.corner_face[c1], mesh.corner_face[c2]
    ok = mesh.face_material[f1] == mesh.face_material[f2]
    ok &= mesh.face_group[f1] == mesh.face_group[f2]
    ok &= mesh.face_smoothing[f1] == mesh.face_smoothing[f2]
    ok &= mesh.face_smoothing[f1] != SMOOTH_OFF
    if crease_deg is not None:
        rel = np.where(edges.corner_forward[c1] == edges.corner_forward[c2], -1.0, 1.0)
        cos = np.einsum("ij,ij->i", fn.unit[f1], fn.unit[f2]) * rel
        has_normal = ~(fn.degenerate[f1] | fn.degenerate[f2])
        ok &= ~has_normal | (cos >= np.cos(np.radians(crease_deg)))
    return ok


def corner_weights(mesh: PolygonMesh, fn: FaceNormals, weights: Weights) -> np.ndarray:
    """(C,) weight of each corner's face normal in its fan's mean; 0 for degenerate faces."""
    weights = Weights(weights)
    if weights is Weights.UNIFORM:
        w = np.ones(mesh.n_corners)
    elif weights is Weights.AREA:
        w = fn.area[mesh.corner_face]
    else:
        w = fn.corner_angle.copy()
    w[fn.degenerate[mesh.corner_face]] = 0.0
    return w


def corner_normals(
    mesh: PolygonMesh,
    edges: EdgeTable,
    fn: FaceNormals,
    classes: Classes,
    weights: Weights = Weights.ANGLE,
    crease_deg: float | None = None,
) -> Fans:
    """Fans of every corner and the corner normals; see the module docstring."""
    c1, c2 = fan_edges(mesh, edges, classes.face_class)
    smooth = smooth_across(mesh, edges, fn, c1, c2, crease_deg)
    c1, c2 = c1[smooth], c2[smooth]

    # Each fan edge (a -> b in face f1, traversed by f2 too) joins f1's corner at a with f2's
    # corner at a, and f1's corner at b with f2's corner at b.
    nxt = mesh.corner_next
    cv = mesh.corner_vertices
    same_dir = cv[c1] == cv[c2]  # f2 runs a -> b as well: input windings disagree
    a = np.concatenate([c1, nxt[c1]])
    b = np.concatenate([np.where(same_dir, c2, nxt[c2]), np.where(same_dir, nxt[c2], c2)])
    flip = np.concatenate([same_dir, same_dir])
    root, parity, conflict = signed_components(mesh.n_corners, a, b, flip)

    normal, corner_output, n_output, n_fallback = _fan_kernel(
        root,
        parity,
        conflict,
        corner_weights(mesh, fn, weights),
        mesh.corner_face,
        fn.unit,
        fn.degenerate,
        classes.face_sign,
        FALLBACK_NORMAL,
    )
    is_root = root == np.arange(mesh.n_corners)
    return Fans(
        corner_normal=normal,
        corner_output=corner_output,
        n_output=int(n_output),
        n_fans=int(is_root.sum()),
        nonorientable_fans=int((conflict & is_root).sum()),
        fallback_corners=int(n_fallback),
    )


@njit(cache=True, nogil=True)
def _fan_kernel(root, parity, conflict, w, corner_face, unit, degenerate, face_sign, fallback_normal):
    """Fan means, fallbacks and output vertex numbering, in two loops over the corners.

    A fan's sum is kept in the frame of its root corner's input winding; a corner with
    parity 1 sees it with the opposite sign. Compiled for the same reason as the face
    kernel: as array operations this was ~2 s for 3.9 M corners, most of it temporaries.
    """
    n = root.shape[0]
    fan_sum = np.zeros((n, 3))
    for c in range(n):
        f = corner_face[c]
        s = -w[c] if parity[c] else w[c]
        r = root[c]
        fan_sum[r, 0] += s * unit[f, 0]
        fan_sum[r, 1] += s * unit[f, 1]
        fan_sum[r, 2] += s * unit[f, 2]
    normal = np.empty((n, 3))
    output = np.empty(n, np.int64)
    number = np.full(2 * n, -1, np.int64)  # output vertex of (root, outward sign)
    n_output = 0
    n_fallback = 0
    for c in range(n):
        f = corner_face[c]
        r = root[c]
        s = -1.0 if parity[c] else 1.0
        x, y, z = s * fan_sum[r, 0], s * fan_sum[r, 1], s * fan_sum[r, 2]
        length = np.sqrt(x * x + y * y + z * z)
        facing = x * unit[f, 0] + y * unit[f, 1] + z * unit[f, 2]
        # Fallbacks, each stated once: an odd cycle around the vertex, a zero mean, or a mean
        # facing away from the corner's own (non-degenerate) face: take the face normal.
        fallback = conflict[r] or length <= 1e-300 or (not degenerate[f] and facing <= 0.0)
        if fallback:
            n_fallback += 1
            if degenerate[f]:
                normal[c, 0], normal[c, 1], normal[c, 2] = fallback_normal
            else:
                g = face_sign[f]
                normal[c, 0], normal[c, 1], normal[c, 2] = g * unit[f, 0], g * unit[f, 1], g * unit[f, 2]
            output[c] = n_output
            n_output += 1
            continue
        g = face_sign[f] / length
        normal[c, 0], normal[c, 1], normal[c, 2] = g * x, g * y, g * z
        key = 2 * r + (1 if (parity[c] == 1) != (face_sign[f] < 0) else 0)
        if number[key] < 0:
            number[key] = n_output
            n_output += 1
        output[c] = number[key]
    return normal, output, n_output, n_fallback
