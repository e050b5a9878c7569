"""The one place that creates a GL context: moderngl standalone on EGL.

Mesa's llvmpipe here, the NVIDIA driver on a GPU machine; OpenGL 3.3 core or newer.
"""

from __future__ import annotations

import functools

from app.errors import PhongError

GL_REQUIRE = 330

INSTALL_HINT = (
    "install Mesa's EGL and DRI drivers (Debian/Ubuntu: apt-get install libegl1 libegl-mesa0 "
    "libgl1-mesa-dri), or run on a machine with a GPU driver that provides EGL"
)


class NoContextError(PhongError):
    """No OpenGL 3.3 context could be created."""


@functools.lru_cache(maxsize=1)
def gl_context():
    """The process-wide headless context (created once; rendering reuses it)."""
    return create_headless_context()


def create_headless_context():
    """A new standalone EGL context, or NoContextError saying what to install."""
    try:
        import moderngl
    except ImportError as exc:  # pragma: no cover - a dependency of the package
        raise NoContextError(f"moderngl is not installed ({exc})") from None
    try:
        ctx = moderngl.create_standalone_context(backend="egl", require=GL_REQUIRE)
    except Exception as exc:  # moderngl raises plain Exception for a missing EGL
        raise NoContextError(
            f"no OpenGL {GL_REQUIRE // 100}.{GL_REQUIRE % 100 // 10} context through EGL ({exc}); {INSTALL_HINT}"
        ) from None
    return ctx


def renderer_name(ctx) -> str:
    return f"{ctx.info['GL_RENDERER']} ({ctx.info['GL_VERSION']})"
