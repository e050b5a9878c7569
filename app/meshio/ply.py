"""PLY (Stanford polygon file): ASCII and binary, polygon faces kept; binary writer.

trimesh's PLY loader triangulates polygons, so PLY is read here. Binary files whose faces
all have the same number of corners (the usual case) are read in one numpy view; mixed
polygon sizes are walked face by face.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.errors import MeshError
from app.mesh import PolygonMesh
from app.meshio.atomic import atomic_output
from app.meshio.text import read_bytes

_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}  # fmt: skip


def _parse_header(name: str, raw: bytes):
    end = raw.find(b"end_header")
    if not raw.startswith(b"ply") or end < 0:
        raise MeshError(name, "expected a PLY header ('ply' ... 'end_header')", 1)
    nl = raw.find(b"\n", end)
    body_start = len(raw) if nl < 0 else nl + 1
    lines = raw[:end].decode("ascii", errors="replace").splitlines()
    fmt = None
    elements: list[dict] = []
    for i, line in enumerate(lines, 1):
        t = line.split()
        if not t or t[0] in ("ply", "comment", "obj_info"):
            continue
        if t[0] == "format" and len(t) >= 2:
            fmt = t[1]
        elif t[0] == "element" and len(t) == 3 and t[2].isdigit():
            elements.append({"name": t[1], "count": int(t[2]), "props": [], "line": i})
        elif t[0] == "property" and elements:
            if len(t) == 5 and t[1] == "list" and t[2] in _TYPES and t[3] in _TYPES:
                elements[-1]["props"].append((t[4], _TYPES[t[2]], _TYPES[t[3]]))
            elif len(t) == 3 and t[1] in _TYPES:
                elements[-1]["props"].append((t[2], _TYPES[t[1]], None))
            else:
                raise MeshError(name, f"header line {line!r}, expected 'property TYPE NAME'", i)
        else:
            raise MeshError(name, f"header line {line!r}, expected a PLY header statement", i)
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise MeshError(name, f"format {fmt!r}, expected ascii or binary_little/big_endian", 2)
    return fmt, elements, body_start


def read_ply(path: str | Path) -> PolygonMesh:
    """Read vertices (x, y, z and optional nx, ny, nz) and polygon faces of a PLY file."""
    name = str(path)
    raw = read_bytes(path)
    fmt, elements, start = _parse_header(name, raw)
    by_name = {e["name"]: e for e in elements}
    if "vertex" not in by_name:
        raise MeshError(name, "no 'vertex' element, expected one")
    if "face" not in by_name or by_name["face"]["count"] == 0:
        raise MeshError(name, f"no faces (found {by_name['vertex']['count']} vertices), expected a 'face' element")
    if fmt == "ascii":
        data = _read_ascii(name, raw[start:], elements)
    else:
        data = _read_binary(name, raw, start, elements, "<" if fmt.endswith("little_endian") else ">")
    vert = data["vertex"]
    for axis in "xyz":
        if axis not in vert:
            raise MeshError(name, f"vertex element has no property {axis!r}")
    vertices = np.stack([vert["x"], vert["y"], vert["z"]], axis=1).astype(np.float64)
    bad = np.flatnonzero(~np.isfinite(vertices).all(axis=1))
    if len(bad):
        raise MeshError(name, f"vertex {int(bad[0])} is {vertices[bad[0]].tolist()}, expected finite coordinates")
    sizes, corners = data["face"]
    n_v = len(vertices)
    small = np.flatnonzero(sizes < 3)
    if len(small):
        raise MeshError(name, f"face {int(small[0])} has {int(sizes[small[0]])} corners, expected at least 3")
    out = np.flatnonzero((corners < 0) | (corners >= n_v))
    if len(out):
        f = int(np.searchsorted(np.cumsum(sizes), out[0], side="right"))
        raise MeshError(name, f"face {f} uses vertex {int(corners[out[0]])}, expected 0..{n_v - 1}")
    offsets = np.zeros(len(sizes) + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    corner_normals = None
    if all(k in vert for k in ("nx", "ny", "nz")):
        vn = np.stack([vert["nx"], vert["ny"], vert["nz"]], axis=1).astype(np.float64)
        corner_normals = vn[corners]
    return PolygonMesh(vertices, offsets, corners, corner_normals=corner_normals, source=name)


def _face_list(name, element):
    lists = [p for p in element["props"] if p[2] is not None]
    idx = [p for p in lists if p[0] in ("vertex_indices", "vertex_index")]
    if not idx:
        raise MeshError(name, "face element has no 'vertex_indices' list", element["line"])
    return idx[0][0]


def _read_ascii(name, body: bytes, elements):
    lines = body.decode("ascii", errors="replace").split("\n")
    pos = 0
    out = {}
    for el in elements:
        rows = [ln.split() for ln in lines[pos : pos + el["count"]]]
        if len(rows) < el["count"]:
            raise MeshError(name, f"file ends inside element {el['name']!r}")
        pos += el["count"]
        if el["name"] == "face":
            key = _face_list(name, el)
            sizes, corners = [], []
            for i, toks in enumerate(rows):
                col = 0
                for prop, _t, it in el["props"]:
                    try:
                        if it is None:
                            col += 1
                            continue
                        k = int(toks[col])
                        vals = [int(v) for v in toks[col + 1 : col + 1 + k]]
                    except (ValueError, IndexError):
                        raise MeshError(name, f"face {i}: {' '.join(toks)!r}, expected 'k i1 .. ik'") from None
                    if len(vals) != k:
                        raise MeshError(name, f"face {i}: {' '.join(toks)!r}, expected {k} indices")
                    col += 1 + k
                    if prop == key:
                        sizes.append(k)
                        corners.extend(vals)
            out["face"] = (np.asarray(sizes, np.int64), np.asarray(corners, np.int64))
        elif all(p[2] is None for p in el["props"]):
            n_props = len(el["props"])
            try:
                table = np.array([r[:n_props] for r in rows], dtype=np.float64).reshape(len(rows), n_props)
            except ValueError:
                raise MeshError(name, f"element {el['name']!r}: expected {n_props} numbers per line") from None
            out[el["name"]] = {p[0]: table[:, j] for j, p in enumerate(el["props"])}
    return out


def _read_binary(name, raw: bytes, pos: int, elements, endian: str):
    out = {}
    for el in elements:
        props = el["props"]
        count = el["count"]
        if all(p[2] is None for p in props):
            dt = np.dtype([(p[0], endian + p[1]) for p in props])
            need = dt.itemsize * count
            if pos + need > len(raw):
                raise MeshError(name, f"file ends inside element {el['name']!r}")
            rec = np.frombuffer(raw, dtype=dt, count=count, offset=pos)
            pos += need
            out[el["name"]] = {p[0]: rec[p[0]] for p in props}
            continue
        key = _face_list(name, el) if el["name"] == "face" else None
        result, pos = _read_list_element(name, raw, pos, el, endian, key)
        if key is not None:
            out["face"] = result
    return out


def _read_list_element(name, raw, pos, el, endian, key):
    """An element with list properties: one numpy view when every list has the first
    record's length, otherwise a walk record by record."""
    props, count = el["props"], el["count"]
    # first record's list lengths
    fields, p = [], pos
    try:
        for prop, t, it in props:
            if it is None:
                fields.append((prop, endian + t))
                p += np.dtype(t).itemsize
            else:
                k = int(np.frombuffer(raw, endian + t, 1, p)[0])
                fields.append((prop + "_n", endian + t))
                fields.append((prop, endian + it, (k,)))
                p += np.dtype(t).itemsize + k * np.dtype(it).itemsize
        dt = np.dtype(fields)
        if count and pos + dt.itemsize * count <= len(raw):
            rec = np.frombuffer(raw, dtype=dt, count=count, offset=pos)
            uniform = all(
                (rec[prop + "_n"] == rec.dtype[prop].shape[0]).all() for prop, t, it in props if it is not None
            )
            if uniform:
                result = None
                if key is not None:
                    k = rec.dtype[key].shape[0]
                    result = (np.full(count, k, np.int64), rec[key].reshape(-1).astype(np.int64))
                return result, pos + dt.itemsize * count
    except ValueError:
        raise MeshError(name, f"file ends inside element {el['name']!r}") from None
    sizes, corners = [], []
    try:
        for _ in range(count):
            for prop, t, it in props:
                if it is None:
                    pos += np.dtype(t).itemsize
                    continue
                k = int(np.frombuffer(raw, endian + t, 1, pos)[0])
                pos += np.dtype(t).itemsize
                vals = np.frombuffer(raw, endian + it, k, pos)
                pos += k * np.dtype(it).itemsize
                if prop == key:
                    sizes.append(k)
                    corners.append(vals.astype(np.int64))
    except ValueError:
        raise MeshError(name, f"file ends inside element {el['name']!r}") from None
    if key is None:
        return None, pos
    flat = np.concatenate(corners) if corners else np.zeros(0, np.int64)
    return (np.asarray(sizes, np.int64), flat), pos


def write_ply(path, positions: np.ndarray, normals: np.ndarray, face_offsets: np.ndarray, corners: np.ndarray):
    """Binary little-endian PLY with per-vertex normals and polygon faces.

    positions, normals : (N, 3); face_offsets : (F + 1,); corners : (C,) into positions
    """
    n, f = len(positions), len(face_offsets) - 1
    header = (
        "ply\nformat binary_little_endian 1.0\ncomment written by phong-revisited\n"
        f"element vertex {n}\nproperty float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        f"element face {f}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    vert = np.concatenate([positions, normals], axis=1).astype("<f4")
    sizes = np.diff(face_offsets)
    if sizes.max(initial=0) > 255:
        raise MeshError(str(path), "a face has more than 255 corners, which PLY's uchar count cannot hold")
    # each face record: uchar count, then int32 indices; built as one byte buffer
    rec_len = 1 + 4 * sizes
    buf = np.zeros(int(rec_len.sum()), dtype=np.uint8)
    rec_start = np.concatenate([[0], np.cumsum(rec_len)[:-1]])
    buf[rec_start] = sizes.astype(np.uint8)
    face_of_corner = np.repeat(np.arange(f), sizes)
    local = np.arange(len(corners)) - face_offsets[:-1][face_of_corner]
    byte_pos = rec_start[face_of_corner] + 1 + 4 * local
    idx_bytes = corners.astype("<i4").view(np.uint8).reshape(-1, 4)
    for b in range(4):
        buf[byte_pos + b] = idx_bytes[:, b]
    with atomic_output(path, "wb") as fh:
        fh.write(header.encode("ascii"))
        fh.write(vert.tobytes())
        fh.write(buf.tobytes())
