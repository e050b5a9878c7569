"""Wavefront OBJ: read polygons as polygons, write ``v``, ``vn`` and ``f v//vn``.

trimesh's OBJ loader triangulates polygons and merges or renumbers vertices, which loses
what the paper needs (faces are cyclic vertex lists, a quad is one face), so OBJ is read
here. Lines are classified in one Python pass; numbers are converted in bulk by numpy.
"""

from __future__ import annotations

import itertools
import warnings as _warnings
from pathlib import Path

import numpy as np

from app.errors import MeshError
from app.mesh import SMOOTH_OFF, SMOOTH_UNSPECIFIED, PolygonMesh
from app.meshio import textfmt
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

    Files of plain ``v``/``vn``/``f`` lines are split into lines and numbers by numpy
    (:func:`_scan_vectorized`); anything unusual (indented lines, line continuations, a
    number that does not parse) goes through the line-by-line reader, which also gives
    the precise message for a bad line.
    """
    path = Path(path)
    name = str(path)
    raw = read_bytes(path)
    if b"\0" in raw[:4096]:
        raise MeshError(name, "not a text OBJ file (binary data found)", line=1)
    scan = _scan_vectorized(name, raw)
    if scan is None:
        scan = _scan_lines(name, raw)
    return _build(name, path, scan)


class _Statements:
    """Everything but ``v``, ``vn`` and ``f``: attribute changes, counts, and the checks."""

    def __init__(self, name):
        self.name = name
        self.materials: dict[str, int] = {}
        self.groups: dict[str, int] = {}
        self.state = (-1, -1, SMOOTH_UNSPECIFIED)
        self.changes: list[tuple[int, int, int, int]] = []  # (line, material, group, smoothing)
        self.mtllib = None
        self.points_lines = 0

    def handle(self, i: int, toks: list[str]) -> None:
        """Statement ``toks`` on line i (1-based); raises MeshError for unknown ones."""
        key = toks[0]
        material, group, smoothing = self.state
        if key in ("g", "o"):
            group = self.groups.setdefault(" ".join(toks[1:]) or "default", len(self.groups))
        elif key == "usemtl":
            material = self.materials.setdefault(" ".join(toks[1:]), len(self.materials))
        elif key == "s":
            value = toks[1] if len(toks) > 1 else "off"
            if value in ("off", "0"):
                smoothing = SMOOTH_OFF
            elif value.isdigit():
                smoothing = int(value)
            else:
                raise MeshError(self.name, f"smoothing group {value!r}, expected a number or 'off'", i)
        elif key == "mtllib":
            self.mtllib = " ".join(toks[1:])
            return
        elif key in ("l", "p"):
            self.points_lines += 1
            return
        elif key in _IGNORED:
            return
        else:
            shown = key if len(key) <= 20 and key.isprintable() else key[:20].encode("unicode_escape").decode()
            raise MeshError(self.name, f"unknown statement {shown!r}, expected an OBJ statement (v, vn, f, ...)", i)
        self.state = (material, group, smoothing)
        self.changes.append((i, material, group, smoothing))

    def face_attributes(self, face_line: np.ndarray) -> np.ndarray:
        """(F, 3) int32 (material, group, smoothing) in force at each face's line."""
        table = np.array([(-1, -1, -1, SMOOTH_UNSPECIFIED), *self.changes], dtype=np.int64)
        at = np.searchsorted(table[:, 0], face_line, side="right") - 1
        return table[at, 1:].astype(np.int32)


def _scan_lines(name: str, raw: bytes) -> dict:
    """The line-by-line reader: every statement, with line numbers for every message."""
    text = raw.decode("utf-8", errors="replace")
    if "\\\n" in text:  # line continuations join lines; later line numbers count joined lines
        text = text.replace("\\\r\n", " ").replace("\\\n", " ")
    st = _Statements(name)
    v_lines, v_no, n_lines, n_no = [], [], [], []
    face_tokens: list[str] = []
    face_size, face_line, face_nv, face_nn = [], [], [], []
    for i, line in enumerate(text.splitlines(), 1):
        toks = line.split()
        if not toks or toks[0][0] == "#":
            continue
        key = toks[0]
        if key == "v":
            v_lines.append(toks)
            v_no.append(i)
        elif key == "vn":
            n_lines.append(toks)
            n_no.append(i)
        elif key in ("f", "fo"):
            face_tokens.extend(toks[1:])
            face_size.append(len(toks) - 1)
            face_line.append(i)
            face_nv.append(len(v_lines))
            face_nn.append(len(n_lines))
        else:
            st.handle(i, toks)
    sizes = np.asarray(face_size, dtype=np.int64)
    corner_line = np.repeat(np.asarray(face_line, dtype=np.int64), sizes)
    v_tok, n_tok = _split_corners(face_tokens)
    return {
        "vertices": _parse_floats(name, v_lines, v_no, "vertex"),
        "normals": _parse_floats(name, n_lines, n_no, "normal"),
        "statements": st,
        "sizes": sizes,
        "face_line": np.asarray(face_line, dtype=np.int64),
        "v_line": np.asarray(v_no, dtype=np.int64),
        "n_line": np.asarray(n_no, dtype=np.int64),
        "face_nv": np.asarray(face_nv, dtype=np.int64),
        "face_nn": np.asarray(face_nn, dtype=np.int64),
        "v_index": _to_int(name, v_tok, corner_line, "vertex"),
        "n_index": None if n_tok is None else _to_int(name, n_tok, corner_line, "normal"),
    }


_SPACE, _TAB, _CR, _NL, _SLASH, _HASH = 32, 9, 13, 10, 47, 35


def _scan_vectorized(name: str, raw: bytes) -> dict | None:
    """Split ``v``/``vn``/``f`` lines with numpy; None when the file needs the line reader."""
    if b"\\\n" in raw or b"\\\r\n" in raw:
        return None
    buf = np.frombuffer(raw, dtype=np.uint8)
    nl = np.flatnonzero(buf == _NL)
    starts = np.concatenate([[0], nl + 1])
    ends = np.concatenate([nl, [len(buf)]])
    has_cr = (ends > starts) & (buf[np.maximum(ends - 1, 0)] == _CR)
    ends = ends - has_cr
    length = ends - starts
    padded = np.concatenate([buf, np.zeros(3, np.uint8)])
    c0, c1, c2 = padded[starts], padded[starts + 1], padded[starts + 2]
    blank1 = (c1 == _SPACE) | (c1 == _TAB)
    is_v = (c0 == ord("v")) & blank1
    is_vn = (c0 == ord("v")) & (c1 == ord("n")) & ((c2 == _SPACE) | (c2 == _TAB))
    is_f = (c0 == ord("f")) & blank1
    skip = (length == 0) | (c0 == _HASH)
    if ((c0 == _SPACE) | (c0 == _TAB)).any():
        return None  # indented lines: let the line reader sort them out
    other = np.flatnonzero(~(is_v | is_vn | is_f | skip))
    st = _Statements(name)
    for i in other.tolist():
        toks = raw[starts[i] : ends[i]].decode("utf-8", errors="replace").split()
        if toks and toks[0] in ("f", "fo", "v", "vn"):
            return None  # 'fo', or v/f glued to something odd
        if toks and toks[0][0] != "#":
            st.handle(i + 1, toks)

    vertices = _numbers(raw, starts[is_v] + 2, ends[is_v], np.float64, (3, 4, 6))
    normals = _numbers(raw, starts[is_vn] + 3, ends[is_vn], np.float64, (3,))
    if vertices is None or normals is None:
        return None
    f_lines = np.flatnonzero(is_f)
    text = b"\n".join([raw[s:e] for s, e in zip((starts[f_lines] + 1).tolist(), ends[f_lines].tolist())])
    corners = _corner_indices(text, len(f_lines))
    if corners is None:
        return None
    sizes, v_index, n_index = corners
    return {
        "vertices": vertices,
        "normals": normals,
        "statements": st,
        "sizes": sizes,
        "face_line": f_lines + 1,
        "v_line": np.flatnonzero(is_v) + 1,
        "n_line": np.flatnonzero(is_vn) + 1,
        "face_nv": np.cumsum(is_v)[f_lines],
        "face_nn": np.cumsum(is_vn)[f_lines],
        "v_index": v_index,
        "n_index": n_index,
    }


def _numbers(raw: bytes, starts, ends, dtype, widths) -> np.ndarray | None:
    """(N, 3) from N line bodies holding one of ``widths`` numbers each; None if not so."""
    if len(starts) == 0:
        return np.zeros((0, 3))
    text = b" ".join([raw[s:e] for s, e in zip(starts.tolist(), ends.tolist())])
    values = _fromstring(text, dtype)
    if values is None:
        return None
    for w in widths:
        if len(values) == w * len(starts):
            return values.reshape(-1, w)[:, :3].astype(np.float64)
    return None


def _corner_indices(text: bytes, n_faces: int):
    """Corner counts and OBJ vertex (and normal) indices of face line bodies joined by
    newlines, or None when some corner has no integer vertex index."""
    if n_faces == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), None
    b = np.frombuffer(text, dtype=np.uint8)
    newline = b == _NL
    boundary = (b == _SPACE) | (b == _TAB) | (b == _CR) | newline
    start = ~boundary
    start[1:] &= boundary[:-1]
    # tokens per line: token starts between consecutive newlines
    cuts = np.searchsorted(np.flatnonzero(start), np.concatenate([[0], np.flatnonzero(newline), [len(b)]]))
    sizes = np.diff(cuts).astype(np.int64)
    n_tokens = int(sizes.sum())
    slash = b == _SLASH
    if not slash.any():
        v_index = _fromstring(text, np.int64)
        return (sizes, v_index, None) if v_index is not None and len(v_index) == n_tokens else None
    # component of each byte inside its token: slashes seen since the token started
    idx = np.arange(len(b))
    token_start = np.maximum.accumulate(np.where(start, idx, 0))
    seen = np.cumsum(slash)
    component = seen - seen[token_start] + slash[token_start]
    v_index = _fromstring(np.where(~slash & (component == 0), b, _SPACE).astype(np.uint8).tobytes(), np.int64)
    if v_index is None or len(v_index) != n_tokens:
        return None
    n_index = _fromstring(np.where(~slash & (component == 2), b, _SPACE).astype(np.uint8).tobytes(), np.int64)
    return sizes, v_index, (n_index if n_index is not None and len(n_index) == n_tokens else None)


def _fromstring(text: bytes, dtype) -> np.ndarray | None:
    """Whitespace-separated numbers parsed in C; None if some token is not one.

    numpy's text mode stops (with a DeprecationWarning) at the first bad token, so the
    caller compares the count with the number of tokens it expects.
    """
    with _warnings.catch_warnings():
        _warnings.simplefilter("ignore")
        try:
            return np.fromstring(text, dtype=dtype, sep=" ")
        except ValueError:
            return None


def _build(name: str, path: Path, scan: dict) -> PolygonMesh:
    """Check and resolve what a scan found, and make the mesh."""
    st: _Statements = scan["statements"]
    vertices, normals, sizes, face_line = scan["vertices"], scan["normals"], scan["sizes"], scan["face_line"]
    if len(sizes) == 0:
        raise MeshError(
            name,
            f"no faces (found {len(vertices)} vertices and {st.points_lines} point/line "
            "statements), expected at least one 'f' statement",
        )
    for what, values, lines in (("vertex", vertices, scan["v_line"]), ("normal", normals, scan["n_line"])):
        bad = np.flatnonzero(~np.isfinite(values).all(axis=1))
        if len(bad):
            k = int(bad[0])
            shown = " ".join(f"{x:g}" for x in values[k])
            raise MeshError(name, f"{what} {shown} is not finite, expected real coordinates", int(lines[k]))
    small = np.flatnonzero(sizes < 3)
    if len(small):
        f = int(small[0])
        raise MeshError(name, f"face with {sizes[f]} corners, expected at least 3", int(face_line[f]))
    offsets = np.zeros(len(sizes) + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    corner_line = np.repeat(face_line, sizes)
    corners = _resolve(name, scan["v_index"], np.repeat(scan["face_nv"], sizes), len(vertices), corner_line, "vertex")
    corner_normals = None
    if scan["n_index"] is not None:
        nn = np.repeat(scan["face_nn"], sizes)
        corner_normals = normals[_resolve(name, scan["n_index"], nn, len(normals), corner_line, "normal")]
    warn: list[str] = []
    if st.mtllib is not None and not (path.parent / st.mtllib).is_file():
        warn.append(f"{name}: material library {st.mtllib!r} not found; materials are kept by name")
    for w in warn:
        _warnings.warn(w, stacklevel=3)
    attr = st.face_attributes(face_line)
    return PolygonMesh(
        vertices,
        offsets,
        corners,
        face_material=attr[:, 0],
        face_group=attr[:, 1],
        face_smoothing=attr[:, 2],
        materials=list(st.materials),
        groups=list(st.groups),
        corner_normals=corner_normals,
        source=name,
        mtllib=st.mtllib,
        warnings=warn,
    )


def _parse_floats(name: str, lines: list[list[str]], line_no: list[int], what: str) -> np.ndarray:
    """(N, 3) float64 from the tokens of ``v x y z [w | r g b]`` / ``vn x y z`` lines."""
    if not lines:
        return np.zeros((0, 3))
    rows = [toks[1:4] for toks in lines]
    try:
        out = np.array(rows, dtype=np.float64)
        ok = out.ndim == 2 and out.shape[1] == 3
    except ValueError:
        ok = False
    if not ok:
        for k, row in enumerate(rows):
            if len(row) != 3 or not all(_is_number(x) for x in row):
                raise MeshError(name, f"{what} {' '.join(row)!r}, expected three numbers", line_no[k])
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


def _to_int(name, tokens, corner_line, what) -> np.ndarray:
    """Index tokens -> int64, naming the line of the first that is not an integer."""
    try:
        return np.array(tokens, dtype=np.int64)
    except (ValueError, OverflowError):
        for k, t in enumerate(tokens):
            try:
                int(t)
            except (ValueError, OverflowError):
                raise MeshError(name, f"{what} index {t!r}, expected an integer", int(corner_line[k])) from None
        raise


def _resolve(name, idx, n_before, n_total, corner_line, what) -> np.ndarray:
    """OBJ's 1-based (or negative, relative) indices -> 0-based, checked in range."""
    out = np.where(idx < 0, n_before + idx, idx - 1)
    bad = np.flatnonzero((idx == 0) | (out < 0) | (out >= n_total))
    if len(bad):
        k = int(bad[0])
        raise MeshError(
            name,
            f"{what} index {int(idx[k])} out of range, expected 1..{n_total} or -1..-{int(n_before[k])}",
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
    head = f"# written by phong-revisited from {Path(mesh.source).name}\n"
    if mesh.mtllib:
        head += f"mtllib {mesh.mtllib}\n"
    parts = [head.encode(), (("v %.9g %.9g %.9g\n" * len(v)) % tuple(v.ravel().tolist())).encode()]
    parts.append(textfmt.fixed_lines("vn ", normals, 6))
    vi = mesh.corner_vertices[corners] + 1
    ni = corner_output[corners] + 1
    parts += _face_lines(mesh, vi, ni)
    with atomic_output(path, "wb") as fh:
        fh.write(b"".join(parts))


def _face_lines(mesh: PolygonMesh, vi: np.ndarray, ni: np.ndarray) -> list[bytes]:
    """The 'f a//b ...' lines, with ``g``/``usemtl``/``s`` statements where attributes change."""
    heads = _attribute_statements(mesh)
    cuts = [*heads, mesh.n_faces] if heads else [0, mesh.n_faces]
    out = []
    for a, b in itertools.pairwise(cuts):
        if a in heads:
            out.append(heads[a].encode())
        s, e = mesh.face_offsets[a], mesh.face_offsets[b]
        out.append(textfmt.face_lines(vi[s:e], ni[s:e], mesh.face_offsets[a : b + 1] - s))
    return out


def _attribute_statements(mesh: PolygonMesh) -> dict[int, str]:
    """The ``g``, ``usemtl`` and ``s`` statements to write before each face whose
    attributes differ from the previous face's: {face: statements}."""
    attrs = np.stack([mesh.face_group, mesh.face_material, mesh.face_smoothing], axis=1)
    if not (attrs != [-1, -1, SMOOTH_UNSPECIFIED]).any():
        return {}
    change = np.ones(mesh.n_faces, dtype=bool)
    change[1:] = (attrs[1:] != attrs[:-1]).any(axis=1)
    heads = {}
    for f in np.flatnonzero(change).tolist():
        g, m, s = attrs[f]
        head = ""
        if g >= 0:
            head += f"g {mesh.groups[g]}\n"
        if m >= 0:
            head += f"usemtl {mesh.materials[m]}\n"
        head += "s off\n" if s == SMOOTH_OFF else (f"s {s}\n" if s > 0 else "")
        heads[f] = head
    return heads
