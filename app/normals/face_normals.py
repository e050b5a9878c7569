"""Pass 1: a normal for every face, up to sign, and the corner weights of pass 3.

The sign that comes out is the one of the input winding (Newell's method follows the
cyclic vertex order); pass 2 decides the real orientation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from app.mesh import PolygonMesh

#: A face is degenerate when its area is at most this fraction of its squared perimeter.
#: A regular triangle has area/perimeter^2 = 0.048, a 1:1e5 sliver about 1e-6; 1e-12 only
#: catches faces that are zero up to rounding (collinear or coincident vertices).
DEGENERATE_AREA_RATIO = 1e-12


@dataclass
class FaceNormals:
    """Result of pass 1.

    Attributes
    ----------
    vector_area : (F, 3) float64, Newell's vector (twice the signed vector area), input winding
    unit : (F, 3) float64, unit face normal in the input winding, (0, 0, 0) for degenerate faces
    area : (F,) float64, face area (the norm of a best-fit projection for warped polygons)
    degenerate : (F,) bool, zero area or fewer than three distinct vertices
    corner_angle : (C,) float64, interior angle at each corner in radians, in [0, 2 pi):
        measured about the face normal from the edge to the next corner to the edge to the
        previous one, so reflex corners of concave polygons are above pi
    volume_term : (F,) float64, centroid . vector_area / 6, input winding (the face's
        share of the signed volume of a closed surface, by the divergence theorem)
    """

    vector_area: np.ndarray
    unit: np.ndarray
    area: np.ndarray
    degenerate: np.ndarray
    corner_angle: np.ndarray
    volume_term: np.ndarray


def face_normals(mesh: PolygonMesh) -> FaceNormals:
    """Newell's method on every face: robust for warped (non-planar) polygons.

    Newell's vector sum_i (p_i - p_0) x (p_{i+1} - p_0) is the normal of the least-squares
    plane of a moderately warped polygon (remark (1) of section 3.1) and for a planar one
    twice its vector area. Points are taken relative to the face's first vertex so large
    coordinates do not cancel.
    """
    vector_area, area, degenerate, unit, angle, volume = _face_kernel(
        mesh.vertices, mesh.face_offsets, mesh.corner_vertices, DEGENERATE_AREA_RATIO
    )
    return FaceNormals(vector_area, unit, area, degenerate, angle, volume)


@njit(cache=True, nogil=True)
def _face_kernel(vertices, offsets, corners, ratio):
    """One loop over the faces: Newell's vector, area, degeneracy, corner angles, volume.

    A compiled loop because the same work as numpy array operations makes ~40 passes over
    (C,)-sized temporaries and took 0.65 s for 1.3 M triangles (this loop: ~30 ms).
    """
    n_faces = offsets.shape[0] - 1
    vector_area = np.zeros((n_faces, 3))
    unit = np.zeros((n_faces, 3))
    area = np.zeros(n_faces)
    volume = np.zeros(n_faces)
    degenerate = np.zeros(n_faces, np.bool_)
    angle = np.zeros(corners.shape[0])
    for f in range(n_faces):
        s, e = offsets[f], offsets[f + 1]
        k = e - s
        if k == 0:
            degenerate[f] = True
            continue
        o = vertices[corners[s]]
        nx = ny = nz = 0.0
        cx = cy = cz = 0.0
        perimeter = 0.0
        for i in range(k):
            a = vertices[corners[s + i]]
            b = vertices[corners[s + (i + 1) % k]]
            ax, ay, az = a[0] - o[0], a[1] - o[1], a[2] - o[2]
            bx, by, bz = b[0] - o[0], b[1] - o[1], b[2] - o[2]
            nx += ay * bz - az * by
            ny += az * bx - ax * bz
            nz += ax * by - ay * bx
            cx += a[0]
            cy += a[1]
            cz += a[2]
            perimeter += np.sqrt((bx - ax) ** 2 + (by - ay) ** 2 + (bz - az) ** 2)
        norm = np.sqrt(nx * nx + ny * ny + nz * nz)
        vector_area[f, 0], vector_area[f, 1], vector_area[f, 2] = nx, ny, nz
        # signed volume term of the divergence theorem, centroid . N / 6
        volume[f] = (cx * nx + cy * ny + cz * nz) / k / 6.0
        flat = k < 3 or norm <= ratio * 2.0 * perimeter * perimeter
        degenerate[f] = flat
        ux = uy = uz = 0.0
        if not flat:
            area[f] = 0.5 * norm
            ux, uy, uz = nx / norm, ny / norm, nz / norm
            unit[f, 0], unit[f, 1], unit[f, 2] = ux, uy, uz
        for i in range(k):
            p = vertices[corners[s + i]]
            q = vertices[corners[s + (i + 1) % k]]
            r = vertices[corners[s + (i - 1 + k) % k]]
            tx, ty, tz = q[0] - p[0], q[1] - p[1], q[2] - p[2]  # to next
            wx, wy, wz = r[0] - p[0], r[1] - p[1], r[2] - p[2]  # to previous
            xx = ty * wz - tz * wy
            xy = tz * wx - tx * wz
            xz = tx * wy - ty * wx
            cos = tx * wx + ty * wy + tz * wz
            if flat:
                sin = np.sqrt(xx * xx + xy * xy + xz * xz)
            else:
                sin = xx * ux + xy * uy + xz * uz
            ang = np.arctan2(sin, cos)
            angle[s + i] = ang + 2.0 * np.pi if ang < 0.0 else ang
    return vector_area, area, degenerate, unit, angle, volume
