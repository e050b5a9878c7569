"""Union-find with parity: connected components of a graph whose edges say "same" or "flipped".

Both pass 2 (faces joined by good-neighbour edges; an edge is "flipped" when the two faces
traverse it in the same direction) and pass 3 (corners of one vertex joined through the
edges of a fan) need the components of such a graph, the sign of each node relative to its
component's root, and whether some cycle has odd parity (a Moebius strip: no consistent
orientation exists).

This is the one compiled kernel of the project: scipy's ``connected_components`` on the
doubled graph took 0.9 s for 1.3 M faces and is twice that for corners; the kernel below is
O(E alpha(E)) and an order of magnitude faster (``phong-revisited bench normals``).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _find(parent, rel, x):
    root = x
    parity = 0
    while parent[root] != root:
        parity ^= rel[root]
        root = parent[root]
    # path compression: point every node on the way straight at the root
    cur = x
    pc = parity
    while parent[cur] != cur:
        nxt = parent[cur]
        pn = pc ^ rel[cur]
        parent[cur] = root
        rel[cur] = pc
        cur = nxt
        pc = pn
    return root, parity


@njit(cache=True, nogil=True)
def union(parent, rel, conflict, a, b, flip):
    """Join nodes a and b, whose signs differ when flip is 1; record an odd cycle."""
    ra, pa = _find(parent, rel, a)
    rb, pb = _find(parent, rel, b)
    want = pa ^ pb ^ flip
    if ra == rb:
        if want != 0:
            conflict[ra] = True
    elif ra < rb:  # the smaller index stays root: the root is the component's first node
        parent[rb] = ra
        rel[rb] = want
        conflict[ra] |= conflict[rb]
    else:
        parent[ra] = rb
        rel[ra] = want
        conflict[rb] |= conflict[ra]


@njit(cache=True, nogil=True)
def new_forest(n):
    return np.arange(n), np.zeros(n, np.uint8), np.zeros(n, np.bool_)


@njit(cache=True, nogil=True)
def flatten(parent, rel):
    """Every node's root and parity to it, (n,) int64 and (n,) uint8."""
    n = parent.shape[0]
    root = np.empty(n, np.int64)
    parity = np.empty(n, np.uint8)
    for x in range(n):
        r, p = _find(parent, rel, x)
        root[x] = r
        parity[x] = p
    return root, parity


@njit(cache=True, nogil=True)
def _signed_union_find(n, a, b, flip):
    parent, rel, conflict = new_forest(n)
    for i in range(a.shape[0]):
        union(parent, rel, conflict, a[i], b[i], flip[i])
    root, parity = flatten(parent, rel)
    return root, parity, conflict


def signed_components(n: int, a: np.ndarray, b: np.ndarray, flip: np.ndarray):
    """Components of n nodes joined by edges (a[i], b[i]) with parity flip[i].

    Parameters
    ----------
    n : number of nodes
    a, b : (E,) int, edge end points
    flip : (E,) bool, True where the two ends must have opposite signs

    Returns
    -------
    root : (n,) int64, the smallest node of each node's component
    parity : (n,) uint8, 1 where the node's sign is opposite to its root's
    conflict : (n,) bool, meaningful at roots: some cycle of the component has odd parity
        (then ``parity`` is the parity along a spanning tree, and some edges disagree)
    """
    a = np.ascontiguousarray(a, dtype=np.int64)
    b = np.ascontiguousarray(b, dtype=np.int64)
    flip = np.ascontiguousarray(flip, dtype=np.uint8)
    return _signed_union_find(np.int64(n), a, b, flip)
