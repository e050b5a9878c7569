"""phong-revisited: van Overveld & Wyvill, *Phong Normal Interpolation Revisited* (1997).

Section 3 (vertex normals for any polygon soup) lives in :mod:`app.normals`;
section 4 (quadratic normal interpolation) in :mod:`app.interpolation` and ``shaders/``.
"""

__version__ = "0.1.0"
