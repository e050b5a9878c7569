"""The polygon mesh: vertices and faces as cyclic vertex lists (the paper's section 3.2).

Faces are stored flat, CSR style: face ``f`` owns the corners
``face_offsets[f] : face_offsets[f + 1]`` of ``corner_vertices``. A quad stays one face of
four corners; nothing here triangulates.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

#: ``face_smoothing`` value of a face with no ``s`` statement: smooth with its neighbours.
SMOOTH_UNSPECIFIED = -1
#: ``face_smoothing`` value of ``s off`` / ``s 0``: the face is shaded flat.
SMOOTH_OFF = 0


#: The empty index array ``corner_face_or_empty`` and ``corner_next_or_empty`` give (writable
#: like the arrays it stands for: numba compiles a read-only array type separately).
_NO_INDEX = np.zeros(0, dtype=np.int64)


@dataclass(eq=False)
class PolygonMesh:
    """A polygon soup with per-face attributes that restrict smoothing.

    Attributes
    ----------
    vertices : (V, 3) float64
    face_offsets : (F + 1,) int64, ``face_offsets[0] == 0``, non-decreasing
    corner_vertices : (C,) int64, vertex index of each corner, ``C == face_offsets[-1]``
    face_material : (F,) int32, index into ``materials`` or -1
    face_group : (F,) int32, index into ``groups`` or -1
    face_smoothing : (F,) int32, OBJ smoothing group: -1 unspecified, 0 off (flat), >0 group
    materials, groups : names
    corner_normals : (C, 3) float64 or None, normals read from the file (``vn``, PLY ``nx``)
    corner_uv : (C, 2) float64 or None, texture coordinates read from the file (OBJ ``vt``,
        PLY ``s t`` / ``u v`` / ``texture_u texture_v`` or a face ``texcoord`` list, glTF
        ``TEXCOORD_0``), finite, one per corner like ``corner_normals``. OBJ's convention
        whatever the format: (0, 0) is the bottom left of the image, v grows upwards
        (glTF's v, which grows downwards, is turned into it on reading and back on writing)
    texture_image : (H, W, 4) uint8 or None, the base-colour texture the file embeds (glTF's
        ``baseColorTexture``), RGBA as stored (sRGB-encoded), row 0 the top of the image
    source : str, where the mesh came from (for messages)
    mtllib : str or None, the OBJ material library named by the file
    warnings : things the reader noticed and accepted (a missing .mtl file, say)
    """

    vertices: np.ndarray
    face_offsets: np.ndarray
    corner_vertices: np.ndarray
    face_material: np.ndarray | None = None
    face_group: np.ndarray | None = None
    face_smoothing: np.ndarray | None = None
    materials: list[str] = field(default_factory=list)
    groups: list[str] = field(default_factory=list)
    corner_normals: np.ndarray | None = None
    corner_uv: np.ndarray | None = None
    texture_image: np.ndarray | None = None
    source: str = "<memory>"
    mtllib: str | None = None
    warnings: list[str] = field(default_factory=list)

    def __post_init__(self):
        self.vertices = np.ascontiguousarray(self.vertices, dtype=np.float64).reshape(-1, 3)
        self.face_offsets = np.ascontiguousarray(self.face_offsets, dtype=np.int64)
        self.corner_vertices = np.ascontiguousarray(self.corner_vertices, dtype=np.int64)
        n_faces = len(self.face_offsets) - 1
        assert n_faces >= 0 and self.face_offsets[0] == 0
        assert self.face_offsets[-1] == len(self.corner_vertices)
        for name in ("face_material", "face_group", "face_smoothing"):
            value = getattr(self, name)
            if value is None:
                fill = SMOOTH_UNSPECIFIED if name == "face_smoothing" else -1
                value = np.full(n_faces, fill, dtype=np.int32)
            value = np.ascontiguousarray(value, dtype=np.int32)
            assert value.shape == (n_faces,), f"{name} has {value.shape}, expected ({n_faces},)"
            setattr(self, name, value)
        if self.corner_normals is not None:
            self.corner_normals = np.ascontiguousarray(self.corner_normals, dtype=np.float64)
            assert self.corner_normals.shape == (len(self.corner_vertices), 3)
        if self.corner_uv is not None:
            self.corner_uv = np.ascontiguousarray(self.corner_uv, dtype=np.float64)
            assert self.corner_uv.shape == (len(self.corner_vertices), 2)
        if self.texture_image is not None:
            self.texture_image = np.ascontiguousarray(self.texture_image, dtype=np.uint8)
            assert self.texture_image.ndim == 3 and self.texture_image.shape[2] == 4

    @classmethod
    def from_faces(cls, vertices, faces, **kwargs) -> PolygonMesh:
        """Build from a list of faces (each a sequence of vertex indices) or an (F, k) array."""
        if isinstance(faces, np.ndarray) and faces.ndim == 2:
            sizes = np.full(len(faces), faces.shape[1], dtype=np.int64)
            corners = faces.reshape(-1)
        else:
            sizes = np.array([len(f) for f in faces], dtype=np.int64)
            corners = (
                np.concatenate([np.asarray(f, dtype=np.int64) for f in faces]) if len(faces) else np.zeros(0, np.int64)
            )
        offsets = np.zeros(len(sizes) + 1, dtype=np.int64)
        np.cumsum(sizes, out=offsets[1:])
        return cls(np.asarray(vertices, dtype=np.float64), offsets, corners, **kwargs)

    # ------------------------------------------------------------------ derived
    @property
    def n_faces(self) -> int:
        return len(self.face_offsets) - 1

    @property
    def n_vertices(self) -> int:
        return len(self.vertices)

    @property
    def n_corners(self) -> int:
        return len(self.corner_vertices)

    @cached_property
    def face_sizes(self) -> np.ndarray:
        """(F,) int64: number of corners of each face."""
        return np.diff(self.face_offsets)

    @cached_property
    def corner_face(self) -> np.ndarray:
        """(C,) int64: the face each corner belongs to."""
        return np.repeat(np.arange(self.n_faces, dtype=np.int64), self.face_sizes)

    @cached_property
    def uniform_face_size(self) -> int:
        """k where every face has k >= 3 corners (a triangle or quad mesh: corner c is then
        corner c % k of face c // k, which the passes compute instead of gathering
        ``corner_face`` at random), else 0."""
        if not self.n_faces:
            return 0
        k = self.n_corners // self.n_faces
        if k < 3 or k * self.n_faces != self.n_corners:
            return 0
        return k if bool(np.all(self.face_sizes == k)) else 0

    @property
    def corner_face_or_empty(self) -> np.ndarray:
        """``corner_face``, or an empty array where ``uniform_face_size`` makes it arithmetic
        (the passes' kernels then never read it, and a triangle mesh of 5 M faces never
        builds its 126 MB)."""
        return self.corner_face if not self.uniform_face_size else _NO_INDEX

    @property
    def corner_next_or_empty(self) -> np.ndarray:
        """``corner_next``, or an empty array where ``uniform_face_size`` makes it arithmetic."""
        return self.corner_next if not self.uniform_face_size else _NO_INDEX

    @cached_property
    def corner_next(self) -> np.ndarray:
        """(C,) int64: the next corner of the same face (cyclically)."""
        nxt = np.arange(1, self.n_corners + 1, dtype=np.int64)
        nonempty = self.face_sizes > 0
        nxt[self.face_offsets[1:][nonempty] - 1] = self.face_offsets[:-1][nonempty]
        return nxt

    def faces_list(self) -> list[list[int]]:
        """The faces as Python lists (for tests and small meshes only)."""
        o = self.face_offsets
        cv = self.corner_vertices.tolist()
        return [cv[o[f] : o[f + 1]] for f in range(self.n_faces)]

    def is_triangles(self) -> bool:
        return bool(self.n_faces) and bool(np.all(self.face_sizes == 3))
