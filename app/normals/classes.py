"""Pass 2: equivalence classes of good neighbours, consistently oriented (section 3.3).

The paper's ``BuildEquivalenceClasses`` grows each class from its first face and orients
each newly reached face against the one it was reached from; a face reached with both
orientations reveals a non-orientable class (footnote 3). Here the same relation is solved
by a union-find with parity: same classes, same orientation up to a flip per class.

Which flip a class gets:

* a closed orientable class (every edge its faces use is used by exactly two of them)
  faces outward: its signed volume is positive;
* any other class keeps the majority of its input winding, weighted by face area (ties
  keep the winding of the class's first face).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.mesh import PolygonMesh
from app.normals.edges import EdgeTable, multi_use_edges, two_use_edges
from app.normals.face_normals import FaceNormals
from app.normals.signed_union import signed_components

#: Below this fraction of the bounding box volume a closed class's signed volume is taken
#: as zero (a flat closed surface, e.g. two coincident sheets) and the majority rule decides.
VOLUME_EPS = 1e-12


@dataclass
class Classes:
    """Result of pass 2.

    Attributes
    ----------
    face_class : (F,) int64, class of each face; classes are numbered by their first face
    face_sign : (F,) int8, +1 where the input winding is kept, -1 where the face is flipped
    orientable : (K,) bool
    closed : (K,) bool, no edge of the class is a boundary or is used by three of its faces
    first_face : (K,) int64
    """

    face_class: np.ndarray
    face_sign: np.ndarray
    orientable: np.ndarray
    closed: np.ndarray
    first_face: np.ndarray

    @property
    def n_classes(self) -> int:
        return len(self.first_face)


def equivalence_classes(
    mesh: PolygonMesh,
    edges: EdgeTable,
    good: tuple[np.ndarray, np.ndarray, np.ndarray],
    fn: FaceNormals,
) -> Classes:
    """Classes over the good edges, oriented; see the module docstring for the rule."""
    _, c1, c2 = good
    cf = mesh.corner_face
    # Two good neighbours are consistent when they traverse their edge in opposite directions.
    flip = edges.corner_forward[c1] == edges.corner_forward[c2]
    root, parity, conflict = signed_components(mesh.n_faces, cf[c1], cf[c2], flip)

    is_root = root == np.arange(mesh.n_faces)
    first_face = np.flatnonzero(is_root)
    class_of_root = np.cumsum(is_root) - 1
    face_class = class_of_root[root]
    n_classes = len(first_face)
    orientable = ~conflict[first_face]
    relative = np.where(parity == 1, -1.0, 1.0)  # sign relative to the class's first face

    closed = _closed_classes(mesh, edges, face_class, n_classes)

    # Signed volume by the divergence theorem: V = 1/6 sum_f c_f . N_f (N_f Newell's vector).
    volume = np.bincount(face_class, weights=fn.volume_term * relative, minlength=n_classes)
    # the threshold in the frame the volume terms are measured in (fn.frame_exponent), so the
    # bounding box's volume neither overflows for a mesh in 1e150 units nor underflows in 1e-150
    extent = np.ptp(mesh.vertices, axis=0) if mesh.n_vertices else np.zeros(3)
    extent = np.ldexp(extent, -fn.frame_exponent)
    vol_eps = VOLUME_EPS * max(float(np.prod(np.maximum(extent, 1e-300))), 1e-300)
    majority = np.bincount(face_class, weights=fn.area * relative, minlength=n_classes)

    use_volume = closed & orientable & (np.abs(volume) > vol_eps)
    class_sign = np.where(use_volume, np.sign(volume), np.where(majority < 0, -1.0, 1.0))
    face_sign = (class_sign[face_class] * relative).astype(np.int8)
    return Classes(face_class, face_sign, orientable, closed, first_face)


def _closed_classes(mesh, edges, face_class, n_classes) -> np.ndarray:
    """(K,) bool: every edge used by the class is used by exactly two of its corner-edges."""
    open_ = np.zeros(n_classes, dtype=bool)
    cf = mesh.corner_face
    # Edges with one use are boundaries; with two, the class(es) of the two faces.
    one = np.flatnonzero(edges.uses == 1)
    open_[face_class[cf[edges.use_corners[edges.use_start[one]]]]] = True
    _, c1, c2 = two_use_edges(edges)
    k1, k2 = face_class[cf[c1]], face_class[cf[c2]]
    split = k1 != k2
    open_[k1[split]] = True
    open_[k2[split]] = True
    # Edges with three or more uses: count the uses of each class on each of them.
    e, corner = multi_use_edges(edges)
    if len(e):
        k = face_class[cf[corner]]
        pair, count = np.unique(e * np.int64(n_classes) + k, return_counts=True)
        open_[(pair % n_classes)[count != 2]] = True
    return ~open_
