"""Mesh + corner normals -> the arrays the GPU draws.

Every corner becomes its own vertex (normals differ per fan anyway) carrying its
object-space position, its normal, its *edge vector* (to the next corner of its primitive)
and the next corner's normal: what the vertex shader needs for the b of that edge's
quadratic, which the geometry shader hands to the fragments.

Triangles are drawn as triangles, quads as ``lines_adjacency`` primitives (four corners)
so they are shaded as quads; polygons with more corners are fanned into triangles.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.mesh import PolygonMesh
from app.meshio import fan_triangles
from app.normals import oriented_faces


@dataclass
class ShadingGeometry:
    """Attributes
    ----------
    triangles : (3 T, 12) float32, per corner: position, normal, edge vector, next normal
    quads : (4 Q, 12) float32, the same for quads
    plain : (3 P, 6) float32, every face fanned into triangles: position, normal (for the
        baseline pipeline without a geometry shader)
    centre : (3,), radius : float, the bounding sphere
    """

    triangles: np.ndarray
    quads: np.ndarray
    plain: np.ndarray
    centre: np.ndarray
    radius: float


def _primitive_vertices(p: np.ndarray, n: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """corners (M, k) corner ids of M primitives -> (M k, 12) position, normal, edge,
    next normal."""
    pos = p[corners]  # (M, k, 3)
    normal = n[corners]
    edge = np.roll(pos, -1, axis=1) - pos
    return np.concatenate([pos, normal, edge, np.roll(normal, -1, axis=1)], axis=2).reshape(-1, 12).astype(np.float32)


def shading_geometry(
    mesh: PolygonMesh, corner_normal: np.ndarray, face_sign: np.ndarray | None = None
) -> ShadingGeometry:
    """Build the draw arrays; faces are written in their oriented winding (``face_sign``)."""
    from app.render.camera import bounding_sphere

    if face_sign is None:
        face_sign = np.ones(mesh.n_faces, dtype=np.int8)
    perm = oriented_faces(mesh, face_sign)  # (C,) corners in written order
    p = mesh.vertices[mesh.corner_vertices]  # (C, 3) per corner
    sizes = mesh.face_sizes
    tri = fan_triangles(mesh.face_offsets, perm)  # (T, 3) corner ids, every face fanned
    tri_face = np.repeat(np.arange(mesh.n_faces), np.maximum(sizes - 2, 0))
    as_triangles = tri[sizes[tri_face] != 4]
    quad_faces = np.flatnonzero(sizes == 4)
    quads = perm[mesh.face_offsets[quad_faces][:, None] + np.arange(4)]
    plain = np.concatenate([p[tri], corner_normal[tri]], axis=2).reshape(-1, 6).astype(np.float32)
    used = np.zeros(mesh.n_vertices, dtype=bool)  # vertices no face uses do not count
    used[mesh.corner_vertices] = True
    centre, radius = bounding_sphere(mesh.vertices[used])
    return ShadingGeometry(
        triangles=_primitive_vertices(p, corner_normal, as_triangles),
        quads=_primitive_vertices(p, corner_normal, quads),
        plain=plain,
        centre=centre,
        radius=radius,
    )
