"""Texture coordinates on output: numbering distinct (output vertex, uv) pairs, and the
texture image between numpy and PIL.

The normals engine numbers its output vertices by (fan, side) (``corner_output``): the
corners of one fan share a position and a normal. A writer that stores one uv per
vertex (PLY, glTF) must also split where those corners have different texture
coordinates (a texture seam); :func:`split_by_uv` does that after the engine, so the
engine's ``n_output`` keeps its meaning. OBJ indexes ``vt`` on its own and needs no split
(:func:`unique_rows` gives its ``vt`` list).
"""

from __future__ import annotations

import numpy as np


def _first_appearance_groups(keys: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(group of each row, first row of each group), groups numbered in the order of their
    first row; rows are equal when every key (N,) array is equal there."""
    n = len(keys[0])
    if n == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    order = np.lexsort(keys[::-1])  # stable: within a group, rows stay in increasing order
    new = np.zeros(n, dtype=bool)
    new[0] = True
    for k in keys:
        ks = k[order]
        new[1:] |= ks[1:] != ks[:-1]
    sorted_group = np.cumsum(new) - 1
    first = order[new]  # the smallest row of each group, groups in sorted order
    rank = np.empty(len(first), np.int64)
    rank[np.argsort(first, kind="stable")] = np.arange(len(first))
    group = np.empty(n, np.int64)
    group[order] = rank[sorted_group]
    return group, np.sort(first)


def unique_rows(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(unique rows in order of first appearance, (N,) index of each row's unique row) of
    an (N, M) float array; -0.0 equals 0.0."""
    values = np.asarray(values, dtype=np.float64) + 0.0  # -0.0 -> 0.0
    group, first = _first_appearance_groups([values[:, j] for j in range(values.shape[1])])
    return values[first], group


def split_by_uv(corner_output: np.ndarray, corner_uv: np.ndarray | None) -> tuple[np.ndarray, int]:
    """(C,) output vertex of each corner and their count, one per distinct (engine output
    vertex, uv) pair; without uv, the engine's own numbering.

    Numbered in the order of each pair's first corner, as the engine numbers its output
    vertices, so a mesh without texture seams gets exactly ``corner_output`` back.
    """
    corner_output = np.asarray(corner_output, dtype=np.int64)
    if corner_uv is None:
        return corner_output, int(corner_output.max(initial=-1)) + 1
    uv = np.asarray(corner_uv, dtype=np.float64) + 0.0
    group, first = _first_appearance_groups([corner_output, uv[:, 0], uv[:, 1]])
    return group, len(first)


def image_array(image) -> np.ndarray:
    """(H, W, 4) uint8 RGBA of a PIL image."""
    return np.ascontiguousarray(np.asarray(image.convert("RGBA"), dtype=np.uint8))


def pil_image(pixels: np.ndarray):
    """The PIL RGBA image of (H, W, 4) uint8 pixels."""
    from PIL import Image

    return Image.fromarray(np.ascontiguousarray(pixels, dtype=np.uint8), "RGBA")
