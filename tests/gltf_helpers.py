"""Hand-made glTF binaries for the reader tests (the reader itself goes through trimesh)."""

import json
import struct

import numpy as np


def glb_bytes(doc: dict, binary: bytes = b"") -> bytes:
    """A GLB container (header, JSON chunk, BIN chunk) around ``doc`` and ``binary``."""
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(js), 0x4E4F534A) + js
    if binary:
        chunks += struct.pack("<II", len(binary), 0x004E4942) + binary
    return b"glTF" + struct.pack("<II", 2, 12 + len(chunks)) + chunks


def triangle_glb(positions, indices, mode=4, uv=None) -> bytes:
    """One primitive of ``mode`` (4: triangles, 0: points) over float32 positions."""
    pos = np.asarray(positions, "<f4")
    idx = np.asarray(indices, "<u4")
    data = pos.tobytes() + idx.tobytes()
    attributes = {"POSITION": 0}
    views = [{"buffer": 0, "byteLength": pos.nbytes}, {"buffer": 0, "byteOffset": pos.nbytes, "byteLength": idx.nbytes}]
    accessors = [
        {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3",
         "min": pos.min(0).tolist(), "max": pos.max(0).tolist()},
        {"bufferView": 1, "componentType": 5125, "count": idx.size, "type": "SCALAR"},
    ]  # fmt: skip
    if uv is not None:
        t = np.asarray(uv, "<f4")
        views.append({"buffer": 0, "byteOffset": len(data), "byteLength": t.nbytes})
        accessors.append({"bufferView": 2, "componentType": 5126, "count": len(t), "type": "VEC2"})
        attributes["TEXCOORD_0"] = 2
        data += t.tobytes()
    doc = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": 1, "mode": mode}]}],
        "buffers": [{"byteLength": len(data)}], "bufferViews": views, "accessors": accessors,
    }  # fmt: skip
    if uv is not None:  # trimesh reads TEXCOORD_0 of primitives with a material (as exporters write them)
        doc["materials"] = [{"pbrMetallicRoughness": {}}]
        doc["meshes"][0]["primitives"][0]["material"] = 0
    return glb_bytes(doc, data)
