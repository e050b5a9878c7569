"""Meshes with known answers, made in code: the paper's zigzag profile and friends."""

from __future__ import annotations

import numpy as np

from app.mesh import PolygonMesh


def zigzag(steps: int = 4, height: float = 1.0, step: float = 1.0, depth: float = 2.0, rows: int = 1) -> PolygonMesh:
    """The zigzag profile of the paper's figure 3, extruded along z: quads.

    Profile points (i * step, height * (i % 2)) in the x-y plane for i = 0..steps; every
    quad spans one profile edge and one of ``rows`` slices of the extrusion. With all vertex
    normals up (+y), linear interpolation shades it flat.
    """
    x = np.arange(steps + 1) * step
    y = height * (np.arange(steps + 1) % 2)
    z = np.linspace(0.0, depth, rows + 1)
    verts = np.array([(x[i], y[i], z[j]) for j in range(rows + 1) for i in range(steps + 1)], dtype=float)

    def vid(i, j):
        return j * (steps + 1) + i

    faces = [[vid(i, j), vid(i, j + 1), vid(i + 1, j + 1), vid(i + 1, j)] for j in range(rows) for i in range(steps)]
    return PolygonMesh.from_faces(verts, faces)
