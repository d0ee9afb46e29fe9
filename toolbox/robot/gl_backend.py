"""Choosing MuJoCo's OpenGL back-end for offscreen rendering, so that rendering never aborts.

MuJoCo picks its back-end from ``MUJOCO_GL`` when it is imported and defaults to GLFW, which on a
machine without a display aborts the process. When ``MUJOCO_GL`` is not set and there is no display
(neither ``DISPLAY`` nor ``WAYLAND_DISPLAY``), the toolbox tries the headless back-ends instead: EGL
(GPU or Mesa), then OSMesa (software). If none opens a context, the frames are skipped with one
:class:`RenderingUnavailableWarning` and everything else goes on.
"""

from __future__ import annotations

import importlib
import os
import sys
import warnings
from typing import Any

from ..exceptions import ToolboxWarning

__all__ = ["RenderingUnavailableWarning", "candidate_backends", "open_renderer"]

#: Headless back-ends, in the order they are tried.
HEADLESS = ("egl", "osmesa")


class RenderingUnavailableWarning(ToolboxWarning):
    """No OpenGL context could be opened: frames are not rendered (everything else is done)."""


def candidate_backends(environ: Any = None, platform: str | None = None) -> tuple[str | None, ...]:
    """The back-ends to try, in order; ``None`` is the one MuJoCo chose at import.

    Args:
        environ: the environment (``os.environ`` by default).
        platform: ``sys.platform`` by default.

    Returns:
        ``(None,)`` when ``MUJOCO_GL`` is set (the user's choice) or on a desktop with a display
        followed by the headless ones; ``("egl", "osmesa")`` on Linux without a display.
    """
    env = os.environ if environ is None else environ
    plat = sys.platform if platform is None else platform
    if env.get("MUJOCO_GL"):
        return (None,)
    if not plat.startswith("linux"):
        return (None,)
    if env.get("DISPLAY") or env.get("WAYLAND_DISPLAY"):
        return (None, *HEADLESS)
    return HEADLESS


def _context_class(backend: str) -> Any:
    """The GLContext class of ``mujoco.<backend>``; a failed import leaves PyOpenGL unchosen.

    MuJoCo's back-end modules set ``PYOPENGL_PLATFORM`` before they load their library, and
    PyOpenGL fixes its platform at its first import: after a failed EGL import both are undone so
    that OSMesa can still be tried.
    """
    before = os.environ.get("PYOPENGL_PLATFORM")
    opengl = {k for k in sys.modules if k == "OpenGL" or k.startswith("OpenGL.")}
    try:
        module = importlib.import_module(f"mujoco.{backend}")
    except BaseException:
        if before is None:
            os.environ.pop("PYOPENGL_PLATFORM", None)
            for k in [k for k in sys.modules if k == "OpenGL" or k.startswith("OpenGL.")]:
                if k not in opengl:
                    del sys.modules[k]
        sys.modules.pop(f"mujoco.{backend}", None)
        raise
    return module.GLContext


def open_renderer(model: Any, height: int, width: int) -> tuple[Any, str]:
    """A :class:`mujoco.Renderer` on the first back-end that opens, and that back-end's name.

    Returns:
        ``(renderer, backend)``, or ``(None, reasons)`` when no back-end worked (after one
        :class:`RenderingUnavailableWarning`).
    """
    import mujoco
    from mujoco.rendering.classic import gl_context

    tried: list[str] = []
    default = getattr(gl_context, "GLContext", None)
    for backend in candidate_backends():
        try:
            if backend is not None:
                gl_context.GLContext = _context_class(backend)
            renderer = mujoco.Renderer(model, height=height, width=width)
        except Exception as exc:  # each back-end fails in its own way (ImportError, GL errors)
            name = backend or os.environ.get("MUJOCO_GL") or "default"
            tried.append(f"{name}: {type(exc).__name__}: {str(exc)[:120]}")
            continue
        finally:
            if default is not None:
                gl_context.GLContext = default
        return renderer, backend or os.environ.get("MUJOCO_GL", "default")
    reasons = "; ".join(tried)
    warnings.warn(
        "no OpenGL context for rendering (tried "
        + reasons
        + "); the frames are skipped. Install EGL or OSMesa, or set MUJOCO_GL.",
        RenderingUnavailableWarning,
        stacklevel=3,
    )
    return None, reasons
