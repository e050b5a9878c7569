"""3-vectors as tuples of three floats, for the numba kernels.

Tuples stay in registers (an array would be allocated per span), and ``add(n, d1)`` compiles
to three floating point additions: the unit the paper counts in ("one vector addition, or
three floating point additions").
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, nogil=True, inline="always")
def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(cache=True, nogil=True, inline="always")
def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(cache=True, nogil=True, inline="always")
def scale(k, a):
    return (k * a[0], k * a[1], k * a[2])


@njit(cache=True, nogil=True, inline="always")
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True, nogil=True, inline="always")
def mul(a, b):
    """Componentwise product (colours)."""
    return (a[0] * b[0], a[1] * b[1], a[2] * b[2])


@njit(cache=True, nogil=True, inline="always")
def unit(a):
    """a / |a|, and 0 for the zero vector."""
    length = math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    if length > 0.0:
        inv = 1.0 / length
        return (a[0] * inv, a[1] * inv, a[2] * inv)
    return (0.0, 0.0, 0.0)


@njit(cache=True, nogil=True, inline="always")
def row(m, i):
    """Row i of a (N, 3) array as a vector."""
    return (m[i, 0], m[i, 1], m[i, 2])
