"""The one exception type the command line turns into a one-line message."""

from __future__ import annotations


class PhongError(Exception):
    """A user-facing error: bad input, an unwritable output, a missing GL context.

    The message names the file (and line or element where known), what was found and
    what was expected. The command line prints it on one line and exits non-zero.
    """


class MeshError(PhongError):
    """A mesh file could not be read or is not a polygon mesh."""

    def __init__(self, path: str, message: str, line: int | None = None):
        where = f"{path}:{line}" if line is not None else str(path)
        super().__init__(f"{where}: {message}")
        self.path = str(path)
        self.line = line
