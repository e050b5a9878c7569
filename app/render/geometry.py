"""Mesh + corner normals -> the arrays the GPU draws.

Every corner becomes its own vertex (normals differ per fan anyway) carrying its
object-space position, its normal and its *edge vector*: to the next corner of its
primitive. With the primitive's normals that is what the geometry shader needs for the b
of each edge's quadratic.

Quads are drawn as ``lines_adjacency`` primitives (four corners) so they are shaded as
quads. Triangles (and polygons with more corners, fanned) are drawn in pairs where two
share an edge inside a fan (``app/render/pairs.py``: ``lines_adjacency`` A B C D, edge
vectors A->B, B->C, C->A, D->B), the rest one by one.

Object space is the mesh's coordinates moved to its bounding sphere's centre and divided
by its radius (:meth:`ShadingGeometry.to_world` maps it back): float32 on the GPU then keeps
its precision for a part at UTM coordinates (4.5e6 + millimetres) and its range for one
measured in 1e100 units, and the edge quadratics do not care (b is scale-invariant).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.mesh import PolygonMesh
from app.meshio import fan_triangles
from app.normals import oriented_faces
from app.render.materials import primitive_uv
from app.render.pairs import pair_triangles

PAIR_NEXT = np.array([1, 2, 0, 1])  # the corner each pair corner's edge vector points to


@dataclass
class ShadingGeometry:
    """Attributes
    ----------
    triangles : (3 T, 9) float32, per corner: position, normal, edge vector; each triangle
        wound to agree with its corner normals
    pairs : (4 P, 9) float32, the same for triangle pairs A B C D (triangles A B C and
        C B D)
    quads : (4 Q, 9) float32, the same for quads, wound alike
    plain : (3 N, 6) float32, every face fanned into triangles, wound alike: position,
        normal (for the baseline pipeline without a geometry shader)
    centre : (3,), radius : float, the bounding sphere (world space: the mesh's coordinates)

    Positions (and edge vectors) are in object space: (world - centre) / scale.
    """

    triangles: np.ndarray
    pairs: np.ndarray
    quads: np.ndarray
    plain: np.ndarray
    centre: np.ndarray
    radius: float
    #: (M k, 2) float32 texture coordinates of each primitive array's corners, where the
    #: mesh has them (PolygonMesh.corner_uv), else None; drawn as the in_uv attribute
    uv: dict | None = None

    @property
    def scale(self) -> float:
        """World units per object-space unit (the radius; 1 for a mesh of one point)."""
        return self.radius if self.radius > 0 else 1.0

    def object_camera(self, camera):
        """``camera`` for this geometry's object space (see ``Camera.in_object_space``)."""
        return camera.in_object_space(self.centre, self.scale)

    def to_object(self, points: np.ndarray) -> np.ndarray:
        """(N, 3) world points -> object space (float64)."""
        return (np.asarray(points, dtype=np.float64) - self.centre) / self.scale

    def to_world(self, points: np.ndarray) -> np.ndarray:
        """(..., 3) object-space points -> world space (float64)."""
        return np.asarray(points, dtype=np.float64) * self.scale + self.centre


def _primitive_vertices(p: np.ndarray, n: np.ndarray, corners: np.ndarray, next_corner=None) -> np.ndarray:
    """corners (M, k) corner ids of M primitives -> (M k, 9) position, normal, edge vector
    to corner ``next_corner[i]`` of the primitive (default: the next one, cyclically)."""
    m, k = corners.shape
    nxt = np.roll(np.arange(k), -1) if next_corner is None else next_corner
    pos = p[corners]  # (M, k, 3)
    out = np.empty((m, k, 9), dtype=np.float32)
    out[..., :3] = pos
    out[..., 3:6] = n[corners]
    np.subtract(pos[:, nxt], pos, out=out[..., 6:], casting="same_kind")
    return out.reshape(-1, 9)


def _agreeing(corners: np.ndarray, p: np.ndarray, n: np.ndarray) -> np.ndarray:
    """corners (M, k) corner ids of triangles or quads -> the same primitives, each wound so
    that its geometric normal (Newell's vector) agrees with the sum of its corner normals
    (corners 1..k-1 reversed where it does not).

    With the engine's normals the oriented winding almost always agrees already; normals
    from a file may point either way. Agreeing windings let ``gl_FrontFacing`` tell
    the fragment shader which side of the surface it sees, with no test per primitive."""
    q = p[corners]  # (M, k, 3)
    r = q[:, 1:] - q[:, :1]  # relative to corner 0, for precision far from the origin
    g = np.cross(r[:, :-1], r[:, 1:]).sum(axis=1)  # for a quad: cross(q2 - q0, q3 - q1)
    disagree = np.einsum("ij,ij->i", g, n[corners].sum(axis=1)) < 0
    out = corners.copy()
    out[disagree, 1:] = corners[disagree, :0:-1]
    return out


def shading_geometry(
    mesh: PolygonMesh, corner_normal: np.ndarray, face_sign: np.ndarray | None = None, pairs: bool = True
) -> ShadingGeometry:
    """Build the draw arrays; faces are written in their oriented winding (``face_sign``).
    ``pairs=False`` draws every triangle on its own (the same image, more vertices)."""
    from app.render.camera import bounding_sphere

    if face_sign is None:
        face_sign = np.ones(mesh.n_faces, dtype=np.int8)
    perm = oriented_faces(mesh, face_sign)  # (C,) corners in written order
    used = np.zeros(mesh.n_vertices, dtype=bool)  # vertices no face uses do not count
    used[mesh.corner_vertices] = True
    centre, radius = bounding_sphere(mesh.vertices[used])
    scale = radius if radius > 0 else 1.0
    p = (mesh.vertices[mesh.corner_vertices] - centre) / scale  # (C, 3) per corner, object space
    sizes = mesh.face_sizes
    tri = _agreeing(fan_triangles(mesh.face_offsets, perm), p, corner_normal)  # (T, 3), every face fanned
    tri_face = np.repeat(np.arange(mesh.n_faces), np.maximum(sizes - 2, 0))
    as_triangles = tri[sizes[tri_face] != 4]
    quad_faces = np.flatnonzero(sizes == 4)
    quads = _agreeing(perm[mesh.face_offsets[quad_faces][:, None] + np.arange(4)], p, corner_normal)
    plain = np.empty((len(tri), 3, 6), dtype=np.float32)
    plain[..., :3] = p[tri]
    plain[..., 3:] = corner_normal[tri]
    plain = plain.reshape(-1, 6)
    if pairs:
        agree = corner_normal if mesh.corner_uv is None else np.hstack([corner_normal, mesh.corner_uv])  # across B C
        paired, as_triangles = pair_triangles(as_triangles, mesh.corner_vertices, agree)
    else:
        paired = np.zeros((0, 4), dtype=as_triangles.dtype)
    uv = None
    if mesh.corner_uv is not None:  # texture coordinates, per corner like the normals
        uv = {k: primitive_uv(mesh.corner_uv, c) for k, c in
              (("tri", as_triangles), ("pair", paired), ("quad", quads), ("plain", tri))}  # fmt: skip
    return ShadingGeometry(
        triangles=_primitive_vertices(p, corner_normal, as_triangles),
        pairs=_primitive_vertices(p, corner_normal, paired, PAIR_NEXT),
        quads=_primitive_vertices(p, corner_normal, quads),
        plain=plain,
        centre=centre,
        radius=radius,
        uv=uv,
    )
