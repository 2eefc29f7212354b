"""The face layer's failures, all :class:`~fapreview.core.errors.FapreviewError` so that the
command line and the app show them as one line."""

from __future__ import annotations

from ..core.errors import FapreviewError


class MeshError(FapreviewError):
    """A head asset (mesh, feature points, maps) that cannot be used; the message names the file."""


class RenderBackendError(FapreviewError):
    """Neither EGL nor OSMesa could make an OpenGL context; names the missing system package."""


class RenderRequestError(FapreviewError, ValueError):
    """A render request the service cannot serve (unknown view or mode, impossible size)."""


class FaceWarning(UserWarning):
    """Something the face could not show as asked (a FAP it cannot show, an implausible value)."""
