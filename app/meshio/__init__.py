"""Loading and saving meshes by file extension: OBJ, OFF, PLY, STL in; OBJ, PLY, GLB out."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.errors import MeshError, PhongError
from app.mesh import PolygonMesh
from app.meshio.obj import read_obj, write_obj
from app.meshio.off import read_off
from app.meshio.ply import read_ply, write_ply
from app.meshio.stl import read_stl
from app.weld import weld

READERS = {".obj": read_obj, ".off": read_off, ".ply": read_ply, ".stl": read_stl}
WRITERS = (".obj", ".ply", ".glb")


def load_mesh(path: str | Path, weld_tolerance: float | None = None) -> PolygonMesh:
    """Read a mesh by its extension. STL is welded (equal positions) by default;
    ``weld_tolerance`` welds any format within that distance (0: equal positions)."""
    path = Path(path)
    reader = READERS.get(path.suffix.lower())
    if reader is None:
        raise MeshError(str(path), f"unknown extension {path.suffix!r}, expected one of {', '.join(READERS)}")
    mesh = reader(path)
    if weld_tolerance is None and path.suffix.lower() == ".stl":
        weld_tolerance = 0.0
    if weld_tolerance is not None:
        mesh = weld(mesh, weld_tolerance)
    return mesh


def load_mesh_reporting(path: str | Path, weld_tolerance: float | None = None) -> PolygonMesh:
    """``load_mesh`` for the commands: what the reader warns about (a missing ``.mtl``)
    goes to stderr as one ``phong-revisited: warning:`` line each."""
    import sys
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mesh = load_mesh(path, weld_tolerance)
    for w in caught:
        print(f"phong-revisited: warning: {w.message}", file=sys.stderr)
    return mesh


def save_mesh(path: str | Path, mesh: PolygonMesh, result) -> None:
    """Write ``mesh`` with the normals of ``result`` (an :class:`app.normals.NormalsResult`).

    Faces keep the input order and cycle, reversed where the face was flipped, so the
    written winding agrees with the normals.
    """
    from app.normals import oriented_faces

    path = Path(path)
    ext = path.suffix.lower()
    if ext not in WRITERS:
        raise PhongError(f"{path}: unknown output extension {path.suffix!r}, expected one of {', '.join(WRITERS)}")
    perm = oriented_faces(mesh, result.face_sign)
    normals = np.zeros((result.n_output, 3))
    normals[result.corner_output] = result.corner_normal
    if ext == ".obj":
        write_obj(path, mesh, perm, result.corner_output, normals)
        return
    positions = np.zeros((result.n_output, 3))
    positions[result.corner_output] = mesh.vertices[mesh.corner_vertices]
    corners = result.corner_output[perm]
    if ext == ".ply":
        write_ply(path, positions, normals, mesh.face_offsets, corners)
    else:
        write_glb(path, positions, normals, mesh.face_offsets, corners)


def write_glb(path, positions, normals, face_offsets, corners) -> None:
    """Binary glTF through trimesh; glTF holds triangles only, so polygons are fanned.

    glTF stores positions as float32: a coordinate that float32 cannot hold (beyond
    3.4e38, or a non-zero one below 1.2e-38) is a PhongError naming the output, not an
    inf or a 0 in the file (.obj keeps every float64, .ply switches to double).
    """
    import trimesh

    from app.meshio.atomic import atomic_output, require_finite
    from app.meshio.ply import fits_float32

    positions = np.asarray(positions, dtype=np.float64)
    normals = np.asarray(normals, dtype=np.float64)
    require_finite(path, vertex_position=positions, normal=normals)
    if not fits_float32(positions):
        tiny = np.finfo(np.float32).tiny
        with np.errstate(over="ignore"):
            f = np.abs(positions.astype(np.float32))
        bad = np.flatnonzero((~np.isfinite(f) | ((f < tiny) & (positions != 0))).any(axis=1))
        raise PhongError(
            f"{path}: vertex position {int(bad[0])} = {positions[bad[0]].tolist()} does not fit glTF's float32"
            " (magnitudes 1.2e-38 .. 3.4e38 or 0); write .obj (float64) or .ply (double) instead"
        )

    tri = fan_triangles(face_offsets, corners)
    mesh = trimesh.Trimesh(positions, tri, vertex_normals=normals, process=False)
    data = mesh.export(file_type="glb")
    with atomic_output(path, "wb") as fh:
        fh.write(data)


def fan_triangles(face_offsets: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """(T, 3) triangles fanning each polygon from its first corner (k - 2 per face)."""
    sizes = np.diff(face_offsets)
    n_tri = np.maximum(sizes - 2, 0)
    face = np.repeat(np.arange(len(sizes)), n_tri)
    local = np.arange(int(n_tri.sum())) - np.repeat(np.cumsum(n_tri) - n_tri, n_tri)
    base = face_offsets[:-1][face]
    return np.stack([corners[base], corners[base + local + 1], corners[base + local + 2]], axis=1)
