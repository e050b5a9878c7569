"""Reading a text mesh file with the errors every reader shares."""

from __future__ import annotations

from pathlib import Path

from app.errors import MeshError


def read_bytes(path: str | Path) -> bytes:
    """The file's bytes, or a MeshError naming the file."""
    try:
        return Path(path).read_bytes()
    except FileNotFoundError:
        raise MeshError(str(path), "no such file") from None
    except IsADirectoryError:
        raise MeshError(str(path), "is a folder, expected a mesh file") from None
    except OSError as exc:
        raise MeshError(str(path), f"cannot read: {exc.strerror or exc}") from None


def read_text(path: str | Path, kind: str) -> list[str]:
    """The file's lines; binary data is an error naming the format expected."""
    raw = read_bytes(path)
    if b"\0" in raw[:4096]:
        raise MeshError(str(path), f"not a text {kind} file (binary data found)", line=1)
    return raw.decode("utf-8", errors="replace").splitlines()
