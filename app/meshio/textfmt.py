"""Compiled text formatting of numbers for the OBJ writer.

Python's ``%`` formatting costs about 0.1 us per number and numpy has no vectorized
integer-to-text; a 1.3 M-face OBJ has 8 M numbers. These kernels write the digits
straight into a byte buffer (measured: 0.2 s -> 0.02 s for 327,680 faces).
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
def _faces_kernel(vi, ni, offsets):
    c = vi.shape[0]
    f = offsets.shape[0] - 1
    buf = np.empty(c * 44 + f * 3, np.uint8)  # two 20-digit numbers, '//' and a separator
    pos = 0
    for face in range(f):
        buf[pos] = 102  # 'f'
        pos += 1
        for k in range(offsets[face], offsets[face + 1]):
            buf[pos] = 32
            pos = _put_int(buf, pos + 1, vi[k], 1)
            buf[pos] = 47
            buf[pos + 1] = 47
            pos = _put_int(buf, pos + 2, ni[k], 1)
        buf[pos] = 10
        pos += 1
    return buf[:pos]


def face_lines(vi: np.ndarray, ni: np.ndarray, offsets: np.ndarray) -> bytes:
    """'f v//n v//n ...' lines: vi, ni (C,) 1-based indices, offsets (F + 1,) into them."""
    return _faces_kernel(
        np.ascontiguousarray(vi, np.int64), np.ascontiguousarray(ni, np.int64), np.ascontiguousarray(offsets)
    ).tobytes()


@njit(cache=True, nogil=True)
def _fixed_kernel(values, decimals, prefix):
    n, m = values.shape
    scale = 10.0**decimals
    buf = np.empty(n * (prefix.shape[0] + m * (decimals + 24)), np.uint8)
    pos = 0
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
            pos = _put_int(buf, pos, scaled // np.int64(scale), 1)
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
    assert np.isfinite(values).all() and (np.abs(values) < 1e12).all()
    return _fixed_kernel(values, decimals, np.frombuffer(prefix.encode("ascii"), np.uint8)).tobytes()
