"""The OpenGL context under every render: which back-end, and a renderer whose whole life is on
one thread. With :mod:`fapreview.face.render`, the only module that touches pyrender and OpenGL.

Why not pyrender's ``OffscreenRenderer`` as it is: it frees its GL objects and its context from
finalisers (``__del__`` of the offscreen renderer, of its renderer and of its platform), and its EGL
clean-up calls ``eglTerminate`` on the EGL display, which every context of the process shares. A
finaliser runs wherever the garbage collector happens to run, often on another service's render
thread, so one closed service could make another thread's context current, delete GL objects
there and terminate the display under every live renderer (``EGL_BAD_DISPLAY``, ``GL_INVALID_
OPERATION``). Here nothing is left to a finaliser: :class:`Offscreen` is made, used and deleted
on its owning thread; deleting it destroys its own context only; the display is initialised
once per process and never terminated (the process's exit releases it).

Back-end: EGL by default, OSMesa as the fallback, chosen before pyrender is first imported (PyOpenGL
binds its platform at import); ``FAPREVIEW_GL=egl|osmesa`` (or ``PYOPENGL_PLATFORM``) forces one.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import threading
import warnings
from typing import Any

import numpy as np

from .errors import FaceWarning, RenderBackendError

BACKENDS: tuple[str, ...] = ("egl", "osmesa")
ENV_VAR = "FAPREVIEW_GL"

_backend: str | None = None
_backend_lock = threading.Lock()

# EGL constants for the ctypes probe (EGL 1.5 headers)
_EGL_PLATFORM_DEVICE_EXT = 0x313F
_EGL_SURFACE_TYPE, _EGL_PBUFFER_BIT = 0x3033, 0x0001
_EGL_RENDERABLE_TYPE, _EGL_OPENGL_BIT = 0x3040, 0x0008
_EGL_DEPTH_SIZE, _EGL_NONE = 0x3025, 0x3038
_EGL_OPENGL_API = 0x30A2
_EGL_CONTEXT_MAJOR_VERSION, _EGL_CONTEXT_MINOR_VERSION = 0x3098, 0x30FB
_EGL_CONTEXT_OPENGL_PROFILE_MASK, _EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT = 0x30FD, 0x0001


# ------------------------------------------------------------------------------------ back-end
def _egl_problem() -> str | None:
    """Why EGL cannot render here (None: it can), found with ctypes so that PyOpenGL is not yet
    bound: a display from the first device, and a GL 4.1 core context made current without a
    surface and released again, which is exactly what pyrender will ask for."""
    name = ctypes.util.find_library("EGL") or "libEGL.so.1"
    try:
        egl = ctypes.CDLL(name)
    except OSError:
        return "libEGL is missing"
    vp, c_int, c_uint = ctypes.c_void_p, ctypes.c_int, ctypes.c_uint
    get_proc = egl.eglGetProcAddress
    get_proc.restype, get_proc.argtypes = vp, [ctypes.c_char_p]
    query, platform_display = get_proc(b"eglQueryDevicesEXT"), get_proc(b"eglGetPlatformDisplayEXT")
    if not query or not platform_display:
        return "EGL has no device extensions (EGL_EXT_device_enumeration)"
    query_fn = ctypes.CFUNCTYPE(c_uint, c_int, ctypes.POINTER(vp), ctypes.POINTER(c_int))(query)
    n = c_int(0)
    if not query_fn(0, None, ctypes.byref(n)) or n.value < 1:
        return "EGL finds no device"
    devices = (vp * n.value)()
    if not query_fn(n.value, devices, ctypes.byref(n)):
        return "EGL finds no device"
    display = ctypes.CFUNCTYPE(vp, c_uint, vp, vp)(platform_display)(
        _EGL_PLATFORM_DEVICE_EXT, devices[0], None)
    if not display:
        return "EGL gives no display for its first device"
    for fn, args, res in (("eglInitialize", [vp, ctypes.POINTER(c_int), ctypes.POINTER(c_int)], c_uint),
                          ("eglChooseConfig", [vp, ctypes.POINTER(c_int), ctypes.POINTER(vp), c_int,
                                               ctypes.POINTER(c_int)], c_uint),
                          ("eglBindAPI", [c_uint], c_uint),
                          ("eglCreateContext", [vp, vp, vp, ctypes.POINTER(c_int)], vp),
                          ("eglMakeCurrent", [vp, vp, vp, vp], c_uint),
                          ("eglDestroyContext", [vp, vp], c_uint)):
        getattr(egl, fn).argtypes, getattr(egl, fn).restype = args, res
    if not egl.eglInitialize(display, ctypes.byref(c_int()), ctypes.byref(c_int())):
        return "eglInitialize fails"
    config_attrs = (c_int * 7)(_EGL_SURFACE_TYPE, _EGL_PBUFFER_BIT, _EGL_RENDERABLE_TYPE,
                               _EGL_OPENGL_BIT, _EGL_DEPTH_SIZE, 24, _EGL_NONE)
    config, found = vp(), c_int(0)
    if not egl.eglChooseConfig(display, config_attrs, ctypes.byref(config), 1, ctypes.byref(found)) \
            or found.value < 1:
        return "EGL has no configuration for desktop OpenGL with a depth buffer"
    if not egl.eglBindAPI(_EGL_OPENGL_API):
        return "EGL cannot bind desktop OpenGL"
    context_attrs = (c_int * 7)(_EGL_CONTEXT_MAJOR_VERSION, 4, _EGL_CONTEXT_MINOR_VERSION, 1,
                                _EGL_CONTEXT_OPENGL_PROFILE_MASK, _EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                _EGL_NONE)
    context = egl.eglCreateContext(display, config, None, context_attrs)
    if not context:
        return "EGL cannot make an OpenGL 4.1 core context"
    try:
        if not egl.eglMakeCurrent(display, None, None, context):
            return "EGL cannot make a context current without a surface"
        egl.eglMakeCurrent(display, None, None, None)
    finally:
        egl.eglDestroyContext(display, context)
    return None


def _osmesa_problem() -> str | None:
    for name in (ctypes.util.find_library("OSMesa"), "libOSMesa.so.8", "libOSMesa.so.6"):
        if not name:
            continue
        try:
            lib = ctypes.CDLL(name)
        except OSError:
            continue
        return None if hasattr(lib, "OSMesaCreateContextAttribs") else "libOSMesa is too old"
    return "libOSMesa is missing"


_EGL_PACKAGES = "install libegl1, libegl-mesa0 and libgl1-mesa-dri"
_OSMESA_PACKAGES = "install libosmesa6"


def choose_backend() -> str:
    """Pick and fix the OpenGL platform ("egl" or "osmesa") for this process, once.

    When EGL was not asked for and cannot render here, OSMesa is used, with one warning that says
    why; when neither works, :class:`RenderBackendError` names the Debian packages to install.
    """
    global _backend
    with _backend_lock:
        if _backend is not None:
            return _backend
        forced = os.environ.get(ENV_VAR) or os.environ.get("PYOPENGL_PLATFORM")
        if forced:
            if forced not in BACKENDS:
                raise RenderBackendError(
                    f"OpenGL platform {forced!r} ({ENV_VAR}) is not supported: use egl or osmesa")
            problem = _egl_problem() if forced == "egl" else _osmesa_problem()
            if problem:
                packages = _EGL_PACKAGES if forced == "egl" else _OSMESA_PACKAGES
                raise RenderBackendError(f"{forced} was asked for ({ENV_VAR}) but {problem}: {packages}")
            choice = forced
        else:
            egl_problem = _egl_problem()
            if egl_problem is None:
                choice = "egl"
            else:
                osmesa_problem = _osmesa_problem()
                if osmesa_problem:
                    raise RenderBackendError(
                        f"no OpenGL back-end: {egl_problem} ({_EGL_PACKAGES}) and {osmesa_problem} "
                        f"({_OSMESA_PACKAGES})")
                warnings.warn(f"EGL cannot render here ({egl_problem}): rendering with OSMesa "
                              f"instead (set {ENV_VAR}=osmesa to choose it and silence this)",
                              FaceWarning, stacklevel=2)
                choice = "osmesa"
        os.environ["PYOPENGL_PLATFORM"] = choice
        _backend = choice
        return choice


def pyrender_module() -> Any:
    """pyrender, imported once the back-end is fixed."""
    choose_backend()
    if not hasattr(np, "infty"):
        np.infty = np.inf  # type: ignore[attr-defined]  # pyrender 0.1.45 uses the alias numpy 2 removed
    try:
        import pyrender
    except ImportError as err:  # pyglet's X libraries, mostly
        raise RenderBackendError(f"pyrender cannot be imported ({err}); install libxrender1") from None
    return pyrender


# -------------------------------------------------------------------------- owned GL lifetime
_classes: dict[str, type] = {}
_classes_lock = threading.Lock()


def _offscreen_class() -> type:
    """pyrender's offscreen renderer with its finalisers taken out and its EGL clean-up kept away
    from ``eglTerminate`` (built once pyrender can be imported)."""
    with _classes_lock:
        if "offscreen" in _classes:
            return _classes["offscreen"]
        pyrender_module()
        from pyrender import OffscreenRenderer
        from pyrender.renderer import Renderer

        class OwnedRenderer(Renderer):
            def __del__(self) -> None:  # freed by Offscreen.delete on its own thread
                pass

        platform = _egl_platform_class() if _backend == "egl" else _osmesa_platform_class()

        class Offscreen(OffscreenRenderer):
            """One renderer and its context, made, used and deleted on the thread that made it."""

            _renderer: Any
            _platform: Any

            def _create(self) -> None:
                self._owner = threading.get_ident()
                self._platform = platform(self.viewport_width, self.viewport_height)
                self._platform.init_context()
                self._platform.make_current()
                self._renderer = OwnedRenderer(self.viewport_width, self.viewport_height)

            def render(self, scene: Any, flags: int = 0, seg_node_map: Any = None) -> Any:
                self._check_thread()
                return super().render(scene, flags, seg_node_map)

            def delete(self) -> None:
                """Free the GL objects and the context, on the owning thread, once."""
                if self._platform is None:
                    return
                self._check_thread()
                self._platform.make_current()
                self._renderer.delete()
                self._platform.delete_context()
                self._renderer = None
                self._platform = None

            def _check_thread(self) -> None:
                if threading.get_ident() != self._owner:
                    raise RuntimeError("an offscreen renderer is used only by the thread that made it")

            def __del__(self) -> None:
                pass

        _classes["offscreen"] = Offscreen
        return Offscreen


def _egl_platform_class() -> type:
    from pyrender.platforms.egl import EGLPlatform, get_device_by_index

    class OwnedEGL(EGLPlatform):
        _egl_display: Any
        _egl_context: Any

        def __init__(self, width: int, height: int) -> None:
            super().__init__(width, height, get_device_by_index(int(os.environ.get("EGL_DEVICE_ID", "0"))))

        def delete_context(self) -> None:
            """Release and destroy this context; the display stays initialised for the others."""
            from OpenGL.EGL import EGL_NO_CONTEXT, EGL_NO_SURFACE, eglDestroyContext, eglMakeCurrent

            if self._egl_display is not None and self._egl_context is not None:
                eglMakeCurrent(self._egl_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT)
                eglDestroyContext(self._egl_display, self._egl_context)
            self._egl_context = None
            self._egl_display = None

        def __del__(self) -> None:
            pass

    return OwnedEGL


def _osmesa_platform_class() -> type:
    from pyrender.platforms.osmesa import OSMesaPlatform

    class OwnedOSMesa(OSMesaPlatform):
        def __del__(self) -> None:
            pass

    return OwnedOSMesa


def make_offscreen(size: int = 512) -> Any:
    """A new offscreen renderer owned by the calling thread; the caller must ``delete()`` it on
    that same thread (:class:`~fapreview.face.render.RenderService` does, when it closes)."""
    return _offscreen_class()(size, size)
