"""OFF (Object File Format): ``OFF``, ``COFF``, ``NOFF`` and ``CNOFF`` headers, polygon faces.

Read here rather than through trimesh, which triangulates polygons on load.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.errors import MeshError
from app.mesh import PolygonMesh
from app.meshio.text import read_text


def read_off(path: str | Path) -> PolygonMesh:
    """Read an ASCII OFF file; extra columns (colours, normals) are ignored."""
    name = str(path)
    lines = read_text(path, "OFF")
    # (line number, tokens) of every line with content, comments stripped
    rows = []
    for i, line in enumerate(lines, 1):
        body = line.split("#", 1)[0].split()
        if body:
            rows.append((i, body))
    if not rows or not rows[0][1][0].endswith("OFF"):
        raise MeshError(name, "expected the header 'OFF'", rows[0][0] if rows else 1)
    header = rows[0][1]
    if len(header) > 1:  # "OFF 8 6 12" on one line
        counts_line, counts, body = rows[0][0], header[1:], rows[1:]
    elif len(rows) > 1:
        counts_line, counts, body = rows[1][0], rows[1][1], rows[2:]
    else:
        raise MeshError(name, "file ends after the header, expected 'vertices faces edges'", rows[0][0])
    try:
        n_v, n_f = int(counts[0]), int(counts[1])
    except (IndexError, ValueError):
        raise MeshError(name, f"counts {' '.join(counts)!r}, expected 'vertices faces edges'", counts_line) from None
    if n_f == 0:
        raise MeshError(name, f"no faces (found {n_v} vertices), expected at least one face")
    if len(body) < n_v + n_f:
        raise MeshError(name, f"file ends after {len(body)} of {n_v + n_f} vertex and face lines")
    v_rows = body[:n_v]
    try:
        vertices = np.array([r[1][:3] for r in v_rows], dtype=np.float64)
        assert vertices.shape == (n_v, 3)
    except (ValueError, AssertionError):
        for ln, toks in v_rows:
            try:
                assert len([float(t) for t in toks[:3]]) == 3
            except (ValueError, AssertionError):
                raise MeshError(name, f"vertex {' '.join(toks)!r}, expected three numbers", ln) from None
        raise
    bad = np.flatnonzero(~np.isfinite(vertices).all(axis=1))
    if len(bad):
        ln, toks = v_rows[int(bad[0])]
        raise MeshError(name, f"vertex {' '.join(toks[:3])} is not finite, expected real coordinates", ln)
    faces = []
    for ln, toks in body[n_v : n_v + n_f]:
        try:
            k = int(toks[0])
            idx = [int(t) for t in toks[1 : 1 + k]]
        except ValueError:
            raise MeshError(name, f"face {' '.join(toks)!r}, expected 'k i1 .. ik'", ln) from None
        if k < 3 or len(idx) != k:
            raise MeshError(name, f"face {' '.join(toks)!r}, expected k >= 3 followed by k indices", ln)
        if min(idx) < 0 or max(idx) >= n_v:
            raise MeshError(name, f"vertex index out of range in {' '.join(toks)!r}, expected 0..{n_v - 1}", ln)
        faces.append(idx)
    return PolygonMesh.from_faces(vertices, faces, source=name)
