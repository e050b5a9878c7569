"""Wavefront OBJ: read polygons as polygons, write ``v``, ``vn`` and ``f v//vn``.

trimesh's OBJ loader triangulates polygons and merges or renumbers vertices, which loses
what the paper needs (faces are cyclic vertex lists, a quad is one face), so OBJ is read
here. Lines are classified in one Python pass; numbers are converted in bulk by numpy.
"""

from __future__ import annotations

import warnings as _warnings
from pathlib import Path

import numpy as np

from app.errors import MeshError
from app.mesh import SMOOTH_OFF, SMOOTH_UNSPECIFIED, PolygonMesh
from app.meshio.atomic import atomic_output
from app.meshio.text import read_bytes

#: Statements that are valid OBJ and carry nothing a polygon mesh needs.
_IGNORED = {
    "vt", "vp", "l", "p", "mg", "lod", "bevel", "c_interp", "d_interp", "shadow_obj",
    "trace_obj", "ctech", "stech", "maplib", "usemap", "cstype", "deg", "bmat", "step",
    "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "con", "call",
    "csh", "vc",
}  # fmt: skip


def read_obj(path: str | Path) -> PolygonMesh:
    """Read an OBJ file: vertices, polygon faces, ``vn`` references, materials, groups and
    smoothing groups. Negative (relative) indices and ``v/vt/vn``, ``v//vn``, ``v//``
    corners are understood; a missing ``.mtl`` is a warning, not an error.
    """
    path = Path(path)
    name = str(path)
    raw = read_bytes(path)
    if b"\0" in raw[:4096]:
        raise MeshError(name, "not a text OBJ file (binary data found)", line=1)
    text = raw.decode("utf-8", errors="replace")
    if "\\\n" in text:  # line continuations: keep the line count so messages stay right
        text = text.replace("\\\r\n", " ").replace("\\\n", " ")
    lines = text.splitlines()

    v_lines: list[str] = []
    v_no: list[int] = []
    n_lines: list[str] = []
    face_tokens: list[str] = []
    face_size: list[int] = []
    face_line: list[int] = []
    face_nv: list[int] = []  # vertices defined before the face (for negative indices)
    face_nn: list[int] = []
    face_attr: list[tuple[int, int, int]] = []
    materials: dict[str, int] = {}
    groups: dict[str, int] = {}
    material, group, smoothing = -1, -1, SMOOTH_UNSPECIFIED
    mtllib = None
    n_points_lines = 0
    n_texcoords = 0

    for i, line in enumerate(lines, 1):
        if not line or line[0] == "#":
            continue
        head = line[:2]
        if head == "v " or head == "v\t":
            v_lines.append(line)
            v_no.append(i)
            continue
        if head == "f " or head == "f\t":
            toks = line.split()
            face_tokens.extend(toks[1:])
            face_size.append(len(toks) - 1)
            face_line.append(i)
            face_nv.append(len(v_lines))
            face_nn.append(len(n_lines))
            face_attr.append((material, group, smoothing))
            continue
        toks = line.split()
        if not toks or toks[0].startswith("#"):
            continue
        key = toks[0]
        if key == "vn":
            n_lines.append(line)
        elif key == "vt":
            n_texcoords += 1
        elif key in ("g", "o"):
            label = " ".join(toks[1:]) or "default"
            group = groups.setdefault(label, len(groups))
        elif key == "usemtl":
            label = " ".join(toks[1:])
            material = materials.setdefault(label, len(materials))
        elif key == "s":
            value = toks[1] if len(toks) > 1 else "off"
            if value in ("off", "0"):
                smoothing = SMOOTH_OFF
            elif value.isdigit():
                smoothing = int(value)
            else:
                raise MeshError(name, f"smoothing group {value!r}, expected a number or 'off'", i)
        elif key == "mtllib":
            mtllib = " ".join(toks[1:])
        elif key in ("l", "p"):
            n_points_lines += 1
        elif key in ("fo",):  # old spelling of f
            toks = toks[1:]
            face_tokens.extend(toks)
            face_size.append(len(toks))
            face_line.append(i)
            face_nv.append(len(v_lines))
            face_nn.append(len(n_lines))
            face_attr.append((material, group, smoothing))
        elif key not in _IGNORED:
            shown = key if len(key) <= 20 and key.isprintable() else key[:20].encode("unicode_escape").decode()
            raise MeshError(name, f"unknown statement {shown!r}, expected an OBJ statement (v, vn, f, ...)", i)

    vertices = _parse_floats(name, v_lines, v_no, "vertex")
    normals = _parse_floats(name, n_lines, None, "normal") if n_lines else np.zeros((0, 3))
    if not face_size:
        raise MeshError(
            name,
            f"no faces (found {len(v_lines)} vertices and {n_points_lines} point/line "
            "statements), expected at least one 'f' statement",
        )

    sizes = np.asarray(face_size, dtype=np.int64)
    small = np.flatnonzero(sizes < 3)
    if len(small):
        f = int(small[0])
        raise MeshError(name, f"face with {sizes[f]} corners, expected at least 3", face_line[f])
    offsets = np.zeros(len(sizes) + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    corner_line = np.repeat(np.asarray(face_line), sizes)
    nv = np.repeat(np.asarray(face_nv, dtype=np.int64), sizes)
    v_tok, n_tok = _split_corners(face_tokens)
    corners = _resolve(name, v_tok, nv, len(vertices), corner_line, "vertex")
    corner_normals = None
    if n_tok is not None:
        nn = np.repeat(np.asarray(face_nn, dtype=np.int64), sizes)
        idx = _resolve(name, n_tok, nn, len(normals), corner_line, "normal")
        corner_normals = normals[idx]

    warn: list[str] = []
    if mtllib is not None and not (path.parent / mtllib).is_file():
        warn.append(f"{name}: material library {mtllib!r} not found; materials are kept by name")
    for w in warn:
        _warnings.warn(w, stacklevel=2)
    attr = np.asarray(face_attr, dtype=np.int32).reshape(-1, 3)
    return PolygonMesh(
        vertices,
        offsets,
        corners,
        face_material=attr[:, 0],
        face_group=attr[:, 1],
        face_smoothing=attr[:, 2],
        materials=list(materials),
        groups=list(groups),
        corner_normals=corner_normals,
        source=name,
        mtllib=mtllib,
        warnings=warn,
    )


def _parse_floats(name: str, lines: list[str], line_no: list[int] | None, what: str) -> np.ndarray:
    """(N, 3) float64 from ``v x y z [w | r g b]`` / ``vn x y z`` lines, checked finite."""
    rows = [ln.split()[1:4] for ln in lines]
    try:
        out = np.array(rows, dtype=np.float64)
        ok = out.ndim == 2 and out.shape[1] == 3
    except ValueError:
        ok = False
    if not ok:
        for k, row in enumerate(rows):
            if len(row) != 3 or not all(_is_number(x) for x in row):
                where = line_no[k] if line_no else None
                raise MeshError(name, f"{what} {' '.join(row)!r}, expected three numbers", where)
    bad = np.flatnonzero(~np.isfinite(out).all(axis=1))
    if len(bad):
        k = int(bad[0])
        where = line_no[k] if line_no else None
        raise MeshError(name, f"{what} {' '.join(rows[k])} is not finite, expected real coordinates", where)
    return out


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _split_corners(tokens: list[str]):
    """Corner tokens 'v', 'v/vt', 'v/vt/vn', 'v//vn', 'v//' -> vertex and normal strings.

    The normal list is None unless every corner names a normal.
    """
    if not any("/" in t for t in tokens):
        return tokens, None
    parts = [t.split("/") for t in tokens]
    v_tok = [p[0] for p in parts]
    n_tok = [p[2] if len(p) > 2 else "" for p in parts]
    if all(n_tok):
        return v_tok, n_tok
    return v_tok, None


def _resolve(name, tokens, n_before, n_total, corner_line, what) -> np.ndarray:
    """OBJ's 1-based (or negative, relative) indices -> 0-based, checked in range."""
    try:
        idx = np.array(tokens, dtype=np.int64)
    except (ValueError, OverflowError):
        for k, t in enumerate(tokens):
            try:
                int(t)
            except (ValueError, OverflowError):
                raise MeshError(name, f"{what} index {t!r}, expected an integer", int(corner_line[k])) from None
        raise
    out = np.where(idx < 0, n_before + idx, idx - 1)
    bad = np.flatnonzero((idx == 0) | (out < 0) | (out >= n_total))
    if len(bad):
        k = int(bad[0])
        raise MeshError(
            name,
            f"{what} index {tokens[k]} out of range, expected 1..{n_total} or -1..-{int(n_before[k])}",
            int(corner_line[k]),
        )
    return out


def write_obj(path, mesh: PolygonMesh, corners: np.ndarray, corner_output: np.ndarray, normals: np.ndarray):
    """Write ``v`` per input vertex, ``vn`` per output normal and ``f v//vn`` per face.

    Parameters
    ----------
    corners : (C,) int64, the written corner order (see ``app.normals.oriented_faces``)
    corner_output : (C,) int64, output normal index of each (input-order) corner
    normals : (N, 3) float64, one per output vertex
    """
    v = mesh.vertices
    parts = [f"# written by phong-revisited from {Path(mesh.source).name}\n"]
    if mesh.mtllib:
        parts.append(f"mtllib {mesh.mtllib}\n")
    parts.append(("v %.9g %.9g %.9g\n" * len(v)) % tuple(v.ravel().tolist()))
    parts.append(("vn %.6f %.6f %.6f\n" * len(normals)) % tuple(normals.ravel().tolist()))
    vi = mesh.corner_vertices[corners] + 1
    ni = corner_output[corners] + 1
    face_lines = _face_lines(mesh, np.stack([vi, ni], axis=1))
    _attribute_statements(mesh, face_lines)
    parts.append("".join(face_lines))
    with atomic_output(path, "w") as fh:
        fh.write("".join(parts))


def _face_lines(mesh: PolygonMesh, pairs: np.ndarray) -> list[str]:
    """One 'f a//b ...' line per face, faces of each size formatted in one operation."""
    lines = np.empty(mesh.n_faces, dtype=object)
    sizes = mesh.face_sizes
    for k in np.unique(sizes):
        faces = np.flatnonzero(sizes == k)
        idx = (mesh.face_offsets[faces][:, None] + np.arange(k)).ravel()
        text = (("f" + " %d//%d" * int(k) + "\n") * len(faces)) % tuple(pairs[idx].ravel().tolist())
        lines[faces] = text.splitlines(keepends=True)
    return lines.tolist()


def _attribute_statements(mesh: PolygonMesh, lines: list[str]) -> None:
    """Prefix ``g``, ``usemtl`` and ``s`` statements where a face's attributes change."""
    attrs = np.stack([mesh.face_group, mesh.face_material, mesh.face_smoothing], axis=1)
    if not (attrs != [-1, -1, SMOOTH_UNSPECIFIED]).any():
        return
    change = np.ones(mesh.n_faces, dtype=bool)
    change[1:] = (attrs[1:] != attrs[:-1]).any(axis=1)
    for f in np.flatnonzero(change):
        g, m, s = attrs[f]
        head = ""
        if g >= 0:
            head += f"g {mesh.groups[g]}\n"
        if m >= 0:
            head += f"usemtl {mesh.materials[m]}\n"
        head += "s off\n" if s == SMOOTH_OFF else (f"s {s}\n" if s > 0 else "")
        lines[f] = head + lines[f]
