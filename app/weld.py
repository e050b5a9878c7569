"""Welding: merge vertices with equal (or, with a tolerance, nearby) positions.

STL files store three fresh vertices per triangle; without welding no two faces share an
edge and every face is its own class. Welding renumbers vertices but keeps every face and
its cycle (a face whose corners merge becomes degenerate, and is reported as such).
"""

from __future__ import annotations

import numpy as np

from app.mesh import PolygonMesh


def weld(mesh: PolygonMesh, tolerance: float = 0.0) -> PolygonMesh:
    """Merge vertices closer than ``tolerance`` (0: exactly equal positions).

    With a tolerance, vertices are joined when within it of each other and merged by
    transitive closure (a chain of close vertices becomes one); the merged vertex takes the
    position of the lowest-numbered one. Unused vertices are kept.
    """
    v = mesh.vertices
    if tolerance > 0:
        from scipy.sparse import coo_array
        from scipy.sparse.csgraph import connected_components
        from scipy.spatial import cKDTree

        pairs = cKDTree(v).query_pairs(r=tolerance, output_type="ndarray")
        graph = coo_array((np.ones(len(pairs), bool), (pairs[:, 0], pairs[:, 1])), shape=(len(v), len(v)))
        _, label = connected_components(graph, directed=False)
        # representative: the lowest vertex index of each component, in order of appearance
        first = np.full(label.max(initial=-1) + 1, len(v), dtype=np.int64)
        np.minimum.at(first, label, np.arange(len(v)))
        order = np.argsort(first)
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        inverse = rank[label]
        keep = first[order]
    else:
        _, keep, inverse = np.unique(v, axis=0, return_index=True, return_inverse=True)
        order = np.argsort(keep)  # number merged vertices by first appearance
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        inverse = rank[inverse.reshape(-1)]
        keep = keep[order]
    return PolygonMesh(
        v[keep],
        mesh.face_offsets,
        inverse[mesh.corner_vertices],
        face_material=mesh.face_material,
        face_group=mesh.face_group,
        face_smoothing=mesh.face_smoothing,
        materials=mesh.materials,
        groups=mesh.groups,
        corner_normals=mesh.corner_normals,
        source=mesh.source,
        mtllib=mesh.mtllib,
        warnings=mesh.warnings,
    )
