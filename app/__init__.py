"""phong-revisited: van Overveld & Wyvill, *Phong Normal Interpolation Revisited* (1997).

Section 3 (vertex normals for any polygon soup) lives in :mod:`app.normals`;
section 4 (quadratic normal interpolation) in :mod:`app.interpolation` and ``shaders/``.
"""

import os as _os

__version__ = "0.1.0"


def numba_cache_fallback(environ=_os.environ) -> str | None:
    """Numba caches the compiled kernels beside the code, or else in the user's
    ``~/.cache/numba``. Where neither can be written (a read-only site-packages and no
    writable home, as in some containers) every command would fail at import ("cannot
    cache function ...: no locator available"), so point ``NUMBA_CACHE_DIR`` at a per-user
    folder in the temporary directory. Returns the folder it set, or None."""
    import tempfile

    if environ.get("NUMBA_CACHE_DIR"):
        return None
    if _os.access(_os.path.dirname(_os.path.abspath(__file__)), _os.W_OK):
        return None
    home = _os.path.expanduser("~")
    cache = _os.path.join(home, ".cache")
    probe = cache if _os.path.isdir(cache) else home
    if _os.path.isdir(probe) and _os.access(probe, _os.W_OK):
        return None
    folder = _os.path.join(tempfile.gettempdir(), f"phong-revisited-numba-{_os.getuid()}")
    environ["NUMBA_CACHE_DIR"] = folder
    return folder


numba_cache_fallback()


def version() -> str:
    """The installed distribution's version; ``__version__`` when run from a bare clone."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as installed

    try:
        return installed("phong-revisited")
    except PackageNotFoundError:
        return __version__
