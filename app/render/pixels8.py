"""8-bit beauty pixels as a PNG keeps them: premultiplied colour from the GPU made straight
and composited over the background, each value rounded to nearest.

``straighten8`` and ``unpremultiply8`` are the literal numpy version; ``compose8`` does the
same in one compiled pass that also flips the rows and places a region in its frame
(``Renderer.render_beauty8``), and is tested against them value for value.
"""

from __future__ import annotations

import itertools
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numba import njit

#: compose8 splits a frame of at least PARALLEL_PIXELS pixels into one band of rows per
#: core (at most COMPOSE_THREADS) on threads of its own: its kernel releases the GIL, and
#: the GL threads are idle by then (1.2 against 1.8 ms on two cores for a 1920x1080 frame).
PARALLEL_PIXELS = 1 << 18
COMPOSE_THREADS = max(1, min(os.cpu_count() or 1, 8))
_pool: ThreadPoolExecutor | None = None


def background8(background) -> np.ndarray:
    """(4,) uint8: what an 8-bit image holds where no mesh is: the background rounded to
    nearest where it has any alpha, transparent black otherwise (``unpremultiply8``)."""
    bg = np.asarray(background, dtype=np.float32)
    if bg[3] > 0:
        return np.rint(np.clip(bg, 0, 1) * 255).astype(np.uint8)
    return np.zeros(4, dtype=np.uint8)


def straighten8(pixels: np.ndarray, background=(0.0, 0.0, 0.0, 0.0)) -> None:
    """In place, on (..., 4) C-contiguous uint8 pixels with colour premultiplied by coverage:
    straight colour composited over ``background`` (straight RGBA in [0, 1]), each value
    rounded to nearest. Only the pixels that need it are touched: a covered pixel (alpha
    255) is already straight, an empty one (alpha 0) is transparent black or the
    background, and only the edge pixels between (a few per cent of a frame) are divided,
    in float32."""
    flat = pixels.reshape(-1, 4)
    alpha = flat[:, 3]
    bg = np.asarray(background, dtype=np.float32)
    edge = np.flatnonzero((alpha - np.uint8(1)) < np.uint8(254))  # 1..254: 0 and 255 wrap past it
    px = flat[edge].astype(np.float32) * (1 / 255)  # premultiplied colour, coverage
    cover = px[:, 3:]
    behind = bg[3] * (1 - cover)  # how much of the background shows
    a = cover + behind
    rgb = (px[:, :3] + bg[:3] * behind) / a
    flat[edge] = np.rint(np.clip(np.concatenate([rgb, a], axis=1), 0, 1) * 255).astype(np.uint8)
    if bg[3] > 0:
        flat[alpha == 0] = background8(bg)


def unpremultiply8(raw: np.ndarray, background=(0.0, 0.0, 0.0, 0.0)) -> np.ndarray:
    """(H, W, 4) uint8 straight-alpha image, top row first, from ``raw``: (H, W, 4) uint8
    colour premultiplied by coverage as GL reads it back (bottom row first), composited over
    ``background`` (straight RGBA in [0, 1]), each value rounded to nearest (``straighten8``)."""
    out = raw[::-1].copy()  # top row first; the one image-sized allocation
    straighten8(out, background)
    return out


def compose8(region: np.ndarray, out: np.ndarray, x0: int, top: int, bg8: np.ndarray, background: np.ndarray) -> None:
    """Fill ``out`` ((H, W, 4) uint8, top row first) with ``bg8`` ((4,) uint8,
    ``background8``) and place ``region`` ((h, w, 4) uint8 premultiplied, bottom row first, as
    GL reads it back) at column ``x0`` and row ``top`` of it, flipped and made straight over
    ``background`` ((4,) float32): ``unpremultiply8`` of the region, value for value, in one
    pass over ``out`` instead of numpy's masks and copies (1.6 against 3.1 ms for a 1.1 M-pixel
    region in a 1920x1080 frame here), split into bands of rows on COMPOSE_THREADS threads
    for a frame of PARALLEL_PIXELS or more."""
    global _pool
    if region.shape[0] and region.shape[1]:
        if not (
            0 <= x0 and x0 + region.shape[1] <= out.shape[1] and 0 <= top and top + region.shape[0] <= out.shape[0]
        ):
            raise ValueError(f"a {region.shape[1]}x{region.shape[0]} region at ({x0}, {top}) leaves the frame")
    bg32 = np.ascontiguousarray(bg8, dtype=np.uint8).view(np.uint32)[0]
    region = np.ascontiguousarray(region)
    region32, out32 = region.view(np.uint32)[..., 0], out.view(np.uint32)[..., 0]
    bg = np.asarray(background, dtype=np.float32)
    h = out.shape[0]
    bands = COMPOSE_THREADS if h * out.shape[1] >= PARALLEL_PIXELS else 1
    if bands == 1:
        _compose8(region, region32, out, out32, np.int64(x0), np.int64(top), bg32, bg)
        return
    if _pool is None:
        _pool = ThreadPoolExecutor(COMPOSE_THREADS, thread_name_prefix="compose8")
    cuts = np.linspace(0, h, bands + 1).astype(np.int64)  # a band of out's rows sees the region from its own row 0
    jobs = [
        _pool.submit(_compose8, region, region32, out[a:b], out32[a:b], np.int64(x0), np.int64(top - a), bg32, bg)
        for a, b in itertools.pairwise(cuts)
    ]
    for job in jobs:
        job.result()


@njit(cache=True, nogil=True)
def _compose8(region, region32, out, out32, x0, top, bg32, bg):
    """The loop of ``compose8`` on the pixels as bytes and as (H, W) uint32 words (a whole
    pixel copied at once), its float32 arithmetic in straighten8's order."""
    rh, rw = region.shape[0], region.shape[1]
    h, w = out.shape[0], out.shape[1]
    scale = np.float32(1 / 255)
    one, zero, full = np.float32(1), np.float32(0), np.float32(255)
    fill_empty = bg[3] > 0
    for y in range(h):
        r = rh - 1 - (y - top)  # the region's row shown on row y (GL's rows run upwards)
        if not 0 <= r < rh:
            for x in range(w):
                out32[y, x] = bg32
            continue
        for x in range(x0):
            out32[y, x] = bg32
        for x in range(x0 + rw, w):
            out32[y, x] = bg32
        for i in range(rw):
            alpha = region[r, i, 3]
            if alpha == 255 or (alpha == 0 and not fill_empty):
                out32[y, x0 + i] = region32[r, i]
            elif alpha == 0:
                out32[y, x0 + i] = bg32
            else:
                cover = np.float32(alpha) * scale
                behind = bg[3] * (one - cover)
                a = cover + behind
                for k in range(3):
                    v = (np.float32(region[r, i, k]) * scale + bg[k] * behind) / a
                    out[y, x0 + i, k] = np.uint8(np.rint(min(max(v, zero), one) * full))
                out[y, x0 + i, 3] = np.uint8(np.rint(min(max(a, zero), one) * full))
