"""phong-revisited: van Overveld & Wyvill, *Phong Normal Interpolation Revisited* (1997).

Section 3 (vertex normals for any polygon soup) lives in :mod:`app.normals`;
section 4 (quadratic normal interpolation) in :mod:`app.interpolation` and ``shaders/``.
"""

__version__ = "0.1.0"


def version() -> str:
    """The installed distribution's version; ``__version__`` when run from a bare clone."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as installed

    try:
        return installed("phong-revisited")
    except PackageNotFoundError:
        return __version__
