"""Text formatting of numbers for the OBJ writer.

Python's ``%`` formatting costs about 0.1 us per number and numpy has no vectorized
integer-to-text; a 1.3 M-face OBJ has 8 M numbers. The compiled kernels write the digits
of indices and of fixed-point normals straight into a byte buffer (measured: 0.2 s ->
0.02 s for 327,680 faces).

Positions are not fixed-point: they need the shortest decimal that reads back as the
same float64, which takes exact (big-integer) arithmetic to find. That is Python's float
repr (David Gay's correctly rounded dtoa), run by ``%`` formatting over the whole array
in C (:func:`shortest_lines`, about 0.5 us per number).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _put_int(buf, pos, value, min_width):
    """Write a non-negative integer at buf[pos:], zero-padded to min_width; new pos."""
    n = 1
    v = value
    while v >= 10:
        v //= 10
        n += 1
    if n < min_width:
        n = min_width
    for k in range(n - 1, -1, -1):
        buf[pos + k] = 48 + value % 10
        value //= 10
    return pos + n


@njit(cache=True, nogil=True)
def _faces_kernel(vi, ti, ni, offsets, with_t):
    c = vi.shape[0]
    f = offsets.shape[0] - 1
    buf = np.empty(c * 66 + f * 3, np.uint8)  # three 20-digit numbers, two '/' and a separator
    pos = 0
    one = np.int64(1)  # a literal 1 here compiled _put_int once more, for Literal[int](1)
    for face in range(f):
        buf[pos] = 102  # 'f'
        pos += 1
        for k in range(offsets[face], offsets[face + 1]):
            buf[pos] = 32
            pos = _put_int(buf, pos + 1, vi[k], one)
            buf[pos] = 47
            if with_t:
                pos = _put_int(buf, pos + 1, ti[k], one)
            else:
                pos += 1
            buf[pos] = 47
            pos = _put_int(buf, pos + 1, ni[k], one)
        buf[pos] = 10
        pos += 1
    return buf[:pos]


def face_lines(vi: np.ndarray, ni: np.ndarray, offsets: np.ndarray, ti: np.ndarray | None = None) -> bytes:
    """'f v//n v//n ...' lines, or 'f v/t/n ...' with ``ti``: vi, ni, ti (C,) 1-based
    indices, offsets (F + 1,) into them."""
    vi = np.ascontiguousarray(vi, np.int64)
    t = vi if ti is None else np.ascontiguousarray(ti, np.int64)
    return _faces_kernel(
        vi, t, np.ascontiguousarray(ni, np.int64), np.ascontiguousarray(offsets), ti is not None
    ).tobytes()


@njit(cache=True, nogil=True)
def _fixed_kernel(values, decimals, prefix):
    n, m = values.shape
    scale = 10.0**decimals
    buf = np.empty(n * (prefix.shape[0] + m * (decimals + 24)), np.uint8)
    pos = 0
    one = np.int64(1)
    for i in range(n):
        for k in range(prefix.shape[0]):
            buf[pos + k] = prefix[k]
        pos += prefix.shape[0]
        for j in range(m):
            x = values[i, j]
            scaled = np.int64(np.rint(abs(x) * scale))
            if x < 0 and scaled > 0:
                buf[pos] = 45  # '-'
                pos += 1
            pos = _put_int(buf, pos, scaled // np.int64(scale), one)
            buf[pos] = 46  # '.'
            pos = _put_int(buf, pos + 1, scaled % np.int64(scale), decimals)
            buf[pos] = 32 if j < m - 1 else 10
            pos += 1
    return buf[:pos]


def fixed_lines(prefix: str, values: np.ndarray, decimals: int = 6) -> bytes:
    """One line per row: prefix then the row's numbers as '%.{decimals}f', space separated.

    values : (N, M) float64, each of magnitude below 1e12 (normals, here)
    """
    values = np.ascontiguousarray(values, dtype=np.float64)
    if not (np.isfinite(values).all() and (np.abs(values) < 1e12).all()):
        raise ValueError("fixed_lines takes finite numbers below 1e12 in magnitude")
    return _fixed_kernel(values, decimals, np.frombuffer(prefix.encode("ascii"), np.uint8)).tobytes()


def shortest_lines(prefix: str, values: np.ndarray) -> bytes:
    """One line per row: prefix then the row's numbers, each the shortest decimal that
    reads back as the same float64 (``repr``: '0.1', '4512345.678912', '1e+300',
    '5e-324', '-0.0'), space separated.

    values : (N, M) float64, finite
    """
    values = np.asarray(values, dtype=np.float64)
    if values.ndim != 2:
        raise ValueError("shortest_lines takes an (N, M) array")
    n, m = values.shape
    line = prefix.replace("%", "%%") + " ".join(["%r"] * m) + "\n"
    return ((line * n) % tuple(values.ravel().tolist())).encode("ascii")
