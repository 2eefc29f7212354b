"""The render port over the face's render service, and the only adapter that needs Qt (QtGui, for
QImage; never the widgets).

No rendering here: the face's :class:`~fapreview.face.render.RenderService` (one GL thread) does
that. This module starts the service off the GUI thread (so the window appears while the GL
context and the head load), and turns finished images into QImages and PNGs on a helper thread so
that neither the GUI nor the GL thread pays for it.
"""

from __future__ import annotations

import hashlib
import os
import threading
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

import numpy as np
from PySide6.QtGui import QImage

from ...core.animation import Timing
from ..model.ports import RenderKey, Rendered


def head_id(mesh_dir: str | os.PathLike[str] | None) -> str:
    """Names the head for the render cache: its folder and a digest of its files, so a changed
    head never shows an old picture."""
    from ...face.mesh import resolve_mesh_dir

    folder = resolve_mesh_dir(mesh_dir)
    digest = hashlib.sha256()
    try:
        for f in sorted(folder.iterdir()):
            if f.is_file():
                digest.update(f.name.encode())
                digest.update(f.read_bytes())
    except OSError:
        digest.update(b"unreadable")
    return f"{folder.name}:{digest.hexdigest()[:16]}"


def qimage_of(rgb: np.ndarray) -> QImage:
    """A QImage that owns a copy of an (H, W, 3) uint8 array (safe off the GUI thread)."""
    rgb = np.ascontiguousarray(rgb[:, :, :3], dtype=np.uint8)
    h, w, _ = rgb.shape
    # Copy into the QImage's own memory rather than wrap the array: wrapping a Python buffer
    # (QImage(data, w, h, ...)) leaves PySide with a reference count it can get wrong at exit.
    image = QImage(w, h, QImage.Format.Format_RGB888)
    stride = image.bytesPerLine()
    view = np.frombuffer(image.bits(), np.uint8, count=stride * h).reshape(h, stride)
    view[:, :3 * w] = rgb.reshape(h, 3 * w)
    return image


class RenderAdapter:
    """:class:`~fapreview.app.model.ports.RenderPort` over
    :class:`fapreview.face.render.RenderService`, which is started on a helper thread: requests
    made before it is ready wait for it."""

    MODES = {"plain": "expression", "heatmap": "heatmap", "difference": "difference"}

    def __init__(self, mesh_dir: str | os.PathLike[str] | None = None) -> None:
        self.mesh_dir = None if mesh_dir is None else str(mesh_dir)
        self._head: str | None = None
        self._ready: Future[Any] = Future()  # the RenderService, once it is up
        self._convert = ThreadPoolExecutor(1, thread_name_prefix="fapreview-encode")
        self._clips = ThreadPoolExecutor(1, thread_name_prefix="fapreview-clip")
        self._closed = False
        threading.Thread(target=self._start, name="fapreview-render-start", daemon=True).start()

    def _start(self) -> None:
        try:
            from ...face.render import RenderService
            service = RenderService(self.mesh_dir)
        except BaseException as err:  # every submit and the window will see it
            self._ready.set_exception(err)
        else:
            self._ready.set_result(service)

    def when_started(self, callback: Callable[[BaseException | None], None]) -> None:
        self._ready.add_done_callback(lambda f: callback(f.exception()))

    def _service(self) -> Any | None:
        """The service when it is up; None while it starts or when it could not start."""
        ready = self._ready
        return ready.result() if ready.done() and ready.exception() is None else None

    @property
    def head(self) -> str:
        if self._head is None:
            self._head = head_id(self.mesh_dir)
        return self._head

    def submit(self, key: RenderKey) -> Future[Rendered]:
        if self._closed:
            raise RuntimeError("the render service is closed")
        out: Future[Rendered] = Future()
        self._ready.add_done_callback(lambda f: self._submit_now(f, key, out))
        return out

    def _request(self, key: RenderKey) -> Any:
        from ...face.render import RenderRequest
        return RenderRequest(values=key.values, view=key.view, size=key.size,
                             mode=self.MODES[key.mode], base_values=key.base)

    def _submit_now(self, ready: Future[Any], key: RenderKey, out: Future[Rendered]) -> None:
        try:
            service = ready.result()
            future = service.submit(self._request(key))
        except BaseException as err:  # handed to the queue
            out.set_exception(err)
            return
        # only a sample's render goes to the store's PNG cache: the rest (player frames, the
        # editor's live previews, context faces) are never encoded
        future.add_done_callback(lambda f: self._hand_over(f, out, key.sample_id is not None))

    def _hand_over(self, done: Future[Any], out: Future[Rendered], png: bool) -> None:
        try:
            self._convert.submit(self._finish, done, out, png)
        except RuntimeError as err:  # the pool is shut down: the app is closing
            out.set_exception(err)

    def _finish(self, done: Future[Any], out: Future[Rendered], encode: bool) -> None:
        try:
            result = done.result()
            image = qimage_of(result.image)
            png = result.png() if encode else None
        except BaseException as err:
            out.set_exception(err)
        else:
            out.set_result(Rendered(image, png))

    def cannot_show(self) -> dict[int, str]:
        """FAP -> why this head cannot show it (tongue, pupils...), once the service is up (the
        face builds the head's rig once; this reads the same cached rig)."""
        service = self._service()
        return {} if service is None else dict(service.unsupported(self.mesh_dir))

    def save_clip(self, key: RenderKey, timing: Timing, out: str) -> Future[str]:
        """Every frame of ``key``'s expression with ``timing`` (``face.clip.render_clip``: the
        animated `.fap` export's frames), written by ``face.clip.write_clip`` to ``out`` (MP4,
        GIF, or a folder of PNG frames) on a helper thread; the path written."""
        if self._closed:
            raise RuntimeError("the render service is closed")
        return self._clips.submit(self._write_clip, key, timing, out)

    def _write_clip(self, key: RenderKey, timing: Timing, out: str) -> str:
        from ...face.clip import clip_kind, render_clip, write_clip

        clip_kind(out)  # a wrong suffix is refused before anything is rendered
        clip = render_clip(self._ready.result(), self._request(key), timing)
        return str(write_clip(clip, out))

    def from_png(self, png: bytes) -> Rendered:
        image = QImage()
        image.loadFromData(png, "PNG")
        image = image.convertToFormat(QImage.Format.Format_RGB888)
        return Rendered(image, None)

    def close(self) -> None:
        self._closed = True
        self._convert.shutdown(wait=False, cancel_futures=True)
        self._clips.shutdown(wait=False, cancel_futures=True)
        service = self._service()
        if service is not None:
            service.close()
