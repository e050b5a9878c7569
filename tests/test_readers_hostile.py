"""Issue 9: every valid file read right, every invalid one refused in one line.

The hostile files are made here, in tmp_path. Every refusal is a MeshError (a PhongError)
naming the file and, where there is one, the line; never a traceback of another kind.
"""

import warnings

import numpy as np
import pytest

from app.errors import MeshError, PhongError
from app.mesh import PolygonMesh
from app.meshio import load_mesh, obj, save_mesh, textfmt
from app.normals import compute_normals


def write(tmp_path, name, data: bytes | str):
    p = tmp_path / name
    p.write_bytes(data.encode() if isinstance(data, str) else data)
    return p


def refused(path, *parts):
    """load_mesh raises a one-line MeshError holding every one of ``parts``."""
    with pytest.raises(MeshError) as info:
        load_mesh(path)
    msg = str(info.value)
    assert "\n" not in msg
    for part in parts:
        assert part in msg, msg
    return msg


def both_readers(path):
    """The OBJ mesh by the vectorized scan (asserted taken) and by the line reader."""
    raw = path.read_bytes().removeprefix(b"\xef\xbb\xbf")
    fast = obj._scan_vectorized(str(path), raw)
    assert fast is not None, "expected the vectorized path"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return obj._build(str(path), path, fast), obj._build(str(path), path, obj._scan_lines(str(path), raw))


def assert_same_mesh(a, b):
    np.testing.assert_array_equal(a.vertices, b.vertices)
    np.testing.assert_array_equal(a.face_offsets, b.face_offsets)
    np.testing.assert_array_equal(a.corner_vertices, b.corner_vertices)
    for attr in ("face_material", "face_group", "face_smoothing"):
        np.testing.assert_array_equal(getattr(a, attr), getattr(b, attr))
    assert a.materials == b.materials and a.groups == b.groups
    if b.corner_normals is None:
        assert a.corner_normals is None
    else:
        np.testing.assert_array_equal(a.corner_normals, b.corner_normals)


TRI = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"

# ----------------------------------------------------------------------------- OBJ


def test_obj_vertex_lines_of_different_widths_keep_their_own_first_three(tmp_path):
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0 0.5 0.5 0.5\nv 1 1 0 1\nv 2 2 0 0.1 0.2 0.3 1\nf 1 2 3 4 5\n"
    p = write(tmp_path, "w.obj", text)
    fast, slow = both_readers(p)
    assert_same_mesh(fast, slow)
    np.testing.assert_array_equal(fast.vertices, [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 2, 0]])


@pytest.mark.parametrize("line", ["v 0 0", "v 0 0 x", "v", "v 0 0 0 x"])
def test_obj_short_or_wordy_vertex_is_refused_naming_its_line(tmp_path, line):
    p = write(tmp_path, "s.obj", f"v 0 0 0\n{line}\nv 0 1 0\nf 1 2 3\n")
    refused(p, "s.obj:2:", "expected three numbers")


@pytest.mark.parametrize("content", ["", "\n\n", "   \n", "# only a comment\n", "\xef\xbb\xbf", "v 0 0 0\n"])
def test_obj_without_faces_is_one_clear_error(tmp_path, content):
    p = write(tmp_path, "e.obj", content.encode("latin-1"))
    refused(p, "e.obj: no faces")


def test_obj_crlf_line_continuation_and_line_numbers_after_it(tmp_path):
    p = write(tmp_path, "c.obj", b"v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 \\\r\n3\r\nf 1 \\\n2 3\nf 1 2 9\r\n")
    refused(p, "c.obj:8:", "vertex index 9 out of range")
    p = write(tmp_path, "d.obj", b"v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 \\\r\n3\r\n")
    assert load_mesh(p).faces_list() == [[0, 1, 2]]


def test_obj_byte_order_mark_is_accepted(tmp_path):
    p = write(tmp_path, "b.obj", b"\xef\xbb\xbf" + TRI.encode() + b"f 1 2 3\n")
    assert load_mesh(p).faces_list() == [[0, 1, 2]]


def test_obj_trailing_comments_are_accepted_on_v_vn_and_f(tmp_path):
    p = write(tmp_path, "t.obj", "v 0 0 0 # origin\nv 1 0 0\t# x\nv 0 1 0\nvn 0 0 1 #up\nf 1//1 2//1 3//1 # a face\n")
    fast, slow = both_readers(p)
    assert_same_mesh(fast, slow)
    assert fast.faces_list() == [[0, 1, 2]] and fast.corner_normals is not None
    # a '#' inside a token is not a comment
    refused(write(tmp_path, "u.obj", TRI + "f 1 2 3#x\n"), "u.obj:4:", "'3#x'")


def test_obj_big_smoothing_groups_never_alias(tmp_path):
    body = "".join(f"s {s}\nf 1 2 3\n" for s in (1, 4294967297, 2147483648, 3, 4294967297, "off"))
    mesh = load_mesh(write(tmp_path, "s.obj", TRI + body))
    s = mesh.face_smoothing.tolist()
    assert s[0] == 1 and s[3] == 3 and s[5] == 0  # numbers that fit are kept
    assert s[1] == s[4] and len({s[0], s[1], s[2], s[3]}) == 4 and min(s[:5]) > 0


@pytest.mark.parametrize(
    ("face", "expected"),
    [
        ("f 1 2 -", "vertex index '-', expected an integer"),
        ("f 1 2 99999999999999999999", "out of range"),
        ("f 1 2 3/", None),  # 'v/' is read as v
        ("f 1/1/1/1 2 3", None),
        ("f //1 2 3", "vertex index ''"),
        ("f 1 2 0", "vertex index 0 out of range"),
        ("f 1 2 -4", "vertex index -4 out of range"),
    ],
)
def test_obj_odd_corners(tmp_path, face, expected):
    p = write(tmp_path, "o.obj", TRI + "vt 0 0\n" + face + "\n")
    if expected is None:
        assert load_mesh(p).faces_list() == [[0, 1, 2]]
    else:
        refused(p, "o.obj:5:", expected)


def test_obj_smoothing_word_is_refused(tmp_path):
    refused(write(tmp_path, "s.obj", TRI + "s ²\nf 1 2 3\n"), "s.obj:4:", "smoothing group")


def test_obj_classic_mac_line_ends(tmp_path):
    p = write(tmp_path, "m.obj", TRI.replace("\n", "\r") + "f 1 2 3\r")
    assert load_mesh(p).faces_list() == [[0, 1, 2]]


def test_obj_fast_path_equals_line_reader_on_a_mixed_file(tmp_path):
    text = (
        "# mixed corner forms\nmtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0 1\nv 0 1 0 0.1 0.2 0.3\n"
        "vt 0 0\nvt 1 0\nvn 0 0 1\nvn 0 0.6 0.8\ng a\nusemtl red\ns 1\n"
        "f 1//1 2//2 3//1\nf 1/1/1 2/2/2 3/2/2 4/1/1 # quad\ng b\ns off\nf 1/1 2/2 3/1\nf -4 -3 -2 -1\n"
        "usemtl blue\nf 1// 2// 4//\n"
    )
    fast, slow = both_readers(write(tmp_path, "x.obj", text))
    assert_same_mesh(fast, slow)
    assert fast.face_sizes.tolist() == [3, 4, 3, 4, 3]
    fast, slow = both_readers(write(tmp_path, "y.obj", TRI + "vt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/-1\n"))
    assert_same_mesh(fast, slow)
    assert fast.corner_normals is not None


def test_obj_own_output_takes_the_fast_path(tmp_path):
    from configurations import flipped_icosphere

    mesh, _ = flipped_icosphere(2, 0.3)
    save_mesh(tmp_path / "o.obj", mesh, compute_normals(mesh))
    fast, slow = both_readers(tmp_path / "o.obj")
    assert_same_mesh(fast, slow)
    assert fast.corner_normals is not None


# ----------------------------------------------------------------------------- OBJ writer


def random_doubles(n=3000, seed=0):
    rng = np.random.default_rng(seed)
    exp = rng.integers(-1074, 1024, n)
    mant = rng.random(n) + 0.5
    vals = np.ldexp(mant, exp)
    vals[rng.random(n) < 0.5] *= -1
    bits = rng.integers(0, 2**63 - 1, n, dtype=np.int64).view(np.float64)  # any bit pattern
    vals = np.concatenate([vals, bits[np.isfinite(bits)]])
    edges = [0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1e300, -1e300, 1.7976931348623157e308]
    vals = np.concatenate([vals, edges])
    vals = np.concatenate([vals, [4512345.678912, 0.1, 1 / 3, 123456789.123456789, 1e16 + 2]])
    return vals[: len(vals) // 3 * 3]


def test_shortest_lines_round_trip_bit_for_bit_and_are_repr():
    vals = random_doubles()
    text = textfmt.shortest_lines("v ", vals.reshape(-1, 3)).decode()
    toks = [t for line in text.splitlines() for t in line.split()[1:]]
    back = np.array([float(t) for t in toks])
    np.testing.assert_array_equal(back.view(np.int64), vals.view(np.int64))  # -0.0 too
    assert toks == [repr(float(x)) for x in vals]  # repr: the shortest that reads back


def test_obj_positions_round_trip_exactly(tmp_path):
    vals = random_doubles(seed=1).reshape(-1, 3)
    vals = vals[np.abs(vals).max(axis=1) < 1e300]  # keep the normals computable... and finite
    n = len(vals)
    mesh = PolygonMesh.from_faces(vals, [[i, (i + 1) % n, (i + 2) % n] for i in range(n)])
    with np.errstate(all="ignore"):
        result = compute_normals(mesh)
    save_mesh(tmp_path / "r.obj", mesh, result)
    back = load_mesh(tmp_path / "r.obj")
    np.testing.assert_array_equal(back.vertices.view(np.int64), mesh.vertices.view(np.int64))
    assert "4512345.678912" in (tmp_path / "r.obj").read_text() or 4512345.678912 not in vals


def test_obj_header_survives_odd_source_names(tmp_path):
    mesh = PolygonMesh.from_faces([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    for source in ("/tmp/caf\udce9.obj", "/tmp/two\nlines.obj", "/tmp/tab\there\r.obj", "/tmp/ünïcode.obj"):
        mesh.source = source
        save_mesh(tmp_path / "h.obj", mesh, compute_normals(mesh))
        head = (tmp_path / "h.obj").read_bytes().split(b"\n")[0].decode("utf-8")
        assert head.startswith("# written by phong-revisited from ")
        back = load_mesh(tmp_path / "h.obj")
        assert back.faces_list() == [[0, 1, 2]]
    assert "ünïcode" in head  # printable names are kept as they are


def test_obj_writer_refuses_non_finite_positions(tmp_path):
    mesh = PolygonMesh.from_faces([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    result = compute_normals(mesh)
    mesh.vertices[1, 0] = np.inf
    with pytest.raises(PhongError, match="not finite"):
        save_mesh(tmp_path / "i.obj", mesh, result)


# ----------------------------------------------------------------------------- OFF

OFF_TRI = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"


@pytest.mark.parametrize(
    ("content", "parts"),
    [
        ("OFF\n-3 1 0\n0 0 0\n", ("n.off:2:", "negative")),
        ("OFF\n3 -1 0\n0 0 0\n1 0 0\n0 1 0\n", ("n.off:2:", "negative")),
        ("OFF -3 1 0\n", ("n.off:1:", "negative")),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n", ("n.off:4:", "file ends after 2 of 3 vertex lines")),
        ("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ("n.off:6:", "1 of 2 face lines")),
        ("OFF\n3000000000 1 0\n0 0 0\n", ("n.off:3:", "file ends")),
        ("OFF\nthree 1 0\n", ("n.off:2:", "counts")),
        ("OFF\n3\n", ("n.off:2:", "counts")),
        ("OFF\n", ("n.off:1:", "file ends after the header")),
        ("", ("n.off:1:", "empty file")),
        ("OFF\n3 1 0\n0 0 x\n1 0 0\n0 1 0\n3 0 1 2\n", ("n.off:3:", "vertex '0 0 x'")),
        ("OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ("n.off:3:", "expected three numbers")),
        ("OFF\n3 1 0\n0 0 nan\n1 0 0\n0 1 0\n3 0 1 2\n", ("n.off:3:", "not finite")),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", ("n.off:6:", "out of range", "3, expected 0..2")),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", ("n.off:6:", "out of range")),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", ("n.off:6:", "2 corners, expected at least 3")),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", ("n.off:6:", "2 indices, expected 3")),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 x\n", ("n.off:6:", "integers")),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2.0\n", ("n.off:6:", "integers")),
        ("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", ("n.off: no faces",)),
        ("4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n", ("n.off:1:", "4-dimensional")),
        ("OFF BINARY\n", ("n.off:1:", "binary OFF")),
        ("PLY\n", ("n.off:1:", "expected 'OFF'")),
    ],
)
def test_off_hostile(tmp_path, content, parts):
    refused(write(tmp_path, "n.off", content), *parts)


@pytest.mark.parametrize(
    "content",
    [
        OFF_TRI,
        "\ufeff" + OFF_TRI,
        OFF_TRI.replace("\n", "\r\n"),
        OFF_TRI.replace("\n", "\r"),
        "# lead\nOFF # header\n3 1 0 # counts\n\n0 0 0 # v0\n1 0 0\n0 1 0 0.5 0.5 0.5 1\n3 0 1 2 255 0 0\n",
        "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 0.5 0.25 0.125\n",  # float colour: the line reader
        "COFF\n3 1\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n",
    ],
)
def test_off_valid_variants(tmp_path, content):
    mesh = load_mesh(write(tmp_path, "v.off", content))
    assert mesh.faces_list() == [[0, 1, 2]]
    np.testing.assert_array_equal(mesh.vertices, [[0, 0, 0], [1, 0, 0], [0, 1, 0]])


def test_off_fast_path_equals_line_reader(tmp_path):
    from app.meshio import off

    rng = np.random.default_rng(3)
    v = rng.standard_normal((40, 3))
    faces = [rng.choice(40, int(rng.integers(3, 7)), replace=False) for _ in range(30)]
    text = "OFF\n40 30 0\n" + "".join(f"{a!r} {b!r} {c!r}\n" for a, b, c in v.tolist())
    text += "".join(f"{len(f)} {' '.join(map(str, f))}\n" for f in faces)
    raw = text.encode()
    fast = off._read_vectorized("f.off", raw)
    assert fast is not None
    slow = off._read_lines("f.off", raw)
    assert_same_mesh(fast, slow)
    np.testing.assert_array_equal(fast.vertices, v)
