"""STL, binary and ASCII: a soup of triangles, three fresh vertices per facet.

Welding (merging vertices with equal positions) is left to :mod:`app.weld`; the reader
keeps every facet's own three vertices.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from app.errors import MeshError
from app.mesh import PolygonMesh
from app.meshio.text import read_bytes

_BINARY_RECORD = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
NEWLINE = b"\n"
_VERTEX = re.compile(rb"^\s*vertex\s+(\S+)\s+(\S+)\s+(\S+)\s*$", re.MULTILINE)


def read_stl(path: str | Path) -> PolygonMesh:
    name = str(path)
    raw = read_bytes(path)
    if len(raw) >= 84:
        n = int(np.frombuffer(raw, "<u4", 1, 80)[0])
        if len(raw) == 84 + 50 * n:
            rec = np.frombuffer(raw, _BINARY_RECORD, n, 84)
            return _soup(name, rec["v"].reshape(-1, 3).astype(np.float64), lambda k: f"facet {k // 3}")
    head = raw[:512].lstrip().lower()
    if not head.startswith(b"solid"):
        raise MeshError(name, "not an STL file: neither binary (size 84 + 50 n) nor ASCII ('solid ...')", 1)
    matches = list(_VERTEX.finditer(raw))
    if not matches:
        raise MeshError(name, "no faces (no 'vertex' lines), expected facets")
    if len(matches) % 3:
        raise MeshError(name, f"{len(matches)} vertex lines, expected three per facet")
    try:
        coords = np.array([m.groups() for m in matches], dtype=np.float64)
    except ValueError:
        for m in matches:
            try:
                [float(x) for x in m.groups()]
            except ValueError:
                line = raw.count(NEWLINE, 0, m.start()) + 1
                raise MeshError(
                    name, f"vertex {m.group(0).strip().decode(errors='replace')!r}, expected numbers", line
                ) from None
        raise

    def where(k):
        return f"line {raw.count(NEWLINE, 0, matches[k].start()) + 1}"

    return _soup(name, coords, where)


def _soup(name, coords: np.ndarray, where) -> PolygonMesh:
    bad = np.flatnonzero(~np.isfinite(coords).all(axis=1))
    if len(bad):
        raise MeshError(name, f"{where(int(bad[0]))}: vertex is not finite, expected real coordinates")
    if len(coords) == 0:
        raise MeshError(name, "no faces (0 facets), expected at least one")
    n = len(coords) // 3
    faces = np.arange(3 * n, dtype=np.int64).reshape(n, 3)
    return PolygonMesh.from_faces(coords, faces, source=name)
