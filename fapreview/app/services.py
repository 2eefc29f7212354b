"""Thin adapters from the app's ports to the real review store and render service.

The only module of the app that knows the store's and the face's classes. No SQL and no rendering
here: the store does the first, the face's :class:`RenderService` (one GL thread) the second; this
module converts types, starts the service off the GUI thread (so the window appears while the GL
context and the head load), and turns finished images into QImages and PNGs on a helper thread so
neither the GUI nor the GL thread pays for it.
"""

from __future__ import annotations

import hashlib
import os
import threading
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
from PySide6.QtGui import QImage

from ..core.generate import Result
from ..review.errors import ExportError
from ..review.export import build_export, export
from ..review.policy import parse_policy
from ..review.store import Store
from ..review.store import Target as StoreTarget
from .ports import (CandidateItem, ExportSummary, RenderKey, Rendered, SampleItem, Target,
                    TargetStatus, Verdict)


# ------------------------------------------------------------------------------------- store


def _store_target(target: Target) -> StoreTarget:
    return StoreTarget(int(target[0]), None if target[1] is None else int(target[1]))


#: Seconds a verdict waits for another process holding the database before the window says so:
#: a reviewer should not stare at a frozen window for the store's batch default of 30 s.
INTERACTIVE_PATIENCE = 3.0


class StoreAdapter:
    """:class:`~fapreview.app.ports.StorePort` over :class:`fapreview.review.store.Store`.
    Targets are (candidate id, sample index or None), as the store's ``Target`` is."""

    def __init__(self, store: Store) -> None:
        self.store = store

    @classmethod
    def open(cls, path: str | os.PathLike[str] | None,
             patience: float = INTERACTIVE_PATIENCE) -> StoreAdapter:
        return cls(Store.open(path, patience=patience))

    @property
    def path(self) -> Path:
        return self.store.path

    def reviewers(self) -> list[str]:
        return self.store.reviewers()

    def ensure_reviewer(self, name: str) -> None:
        self.store.ensure_reviewer(name)

    def add_result(self, result: Result, reviewer: str) -> list[Any]:
        request_id = self.store.add_result(result, reviewer)
        return [row.id for row in self.store.candidates(request_id=request_id)]

    def candidates(self) -> list[CandidateItem]:
        items = []
        for d in self.store.candidate_details(policy=None):
            samples = tuple(SampleItem(s.index, s.index, s.sample.seed, s.sample.values)
                            for s in d.samples)
            items.append(CandidateItem(d.row.id, d.row.label, d.row.key, d.candidate.faps,
                                       d.candidate.trace, samples))
        return items

    def statuses(self, reviewer: str) -> dict[Target, TargetStatus]:
        return {(t.candidate_id, t.sample_index): TargetStatus(st.mine, st.status)
                for t, st in self.store.statuses(reviewer).items()}

    def data_version(self) -> int:
        return self.store.data_version()

    def record(self, reviewer: str, target: Target, verdict: Verdict, comment: str | None,
               seconds: float | None) -> None:
        self.store.record_verdict(reviewer, _store_target(target), verdict, comment, seconds)

    def undo(self, reviewer: str) -> Target | None:
        row = self.store.undo(reviewer)
        return None if row is None else (row.target.candidate_id, row.target.sample_index)

    def cached_png(self, key: RenderKey, head: str) -> bytes | None:
        if key.sample_id is None or key.mode != "plain":
            return None
        return self.store.cached_render(_store_target(key.sample_id), key.view,
                                        (key.size, key.size), head)

    def cache_png(self, key: RenderKey, head: str, png: bytes) -> None:
        if key.sample_id is None or key.mode != "plain":
            return
        self.store.cache_render(_store_target(key.sample_id), key.view, (key.size, key.size),
                                head, png)

    def export_preview(self, policy: str, animated: bool) -> ExportSummary:
        try:
            report = build_export(self.store, parse_policy(policy), animated)
        except ExportError as err:
            return ExportSummary(None, (), 0, 0, str(err))
        names = tuple(sorted(report.contents))
        profiles, faps = report.profiles, report.fap_files
        return ExportSummary(None, names, profiles, len(faps),
                             f"{profiles} approved profile(s) and {len(faps)} approved sample(s): "
                             f"{len(faps)} .fap file(s) "
                             f"({'animated' if animated else 'static'}), profiles.json "
                             f"(loads back with --library) and summary.csv")

    def export(self, out_dir: Path, policy: str, animated: bool) -> ExportSummary:
        report = export(self.store, out_dir, policy, animated)
        return ExportSummary(report.out_dir, report.files, report.profiles, len(report.fap_files),
                             f"wrote {len(report.files)} file(s) to {report.out_dir}: "
                             f"{report.profiles} profile(s), {len(report.fap_files)} .fap file(s)")

    def close(self) -> None:
        self.store.close()


# ------------------------------------------------------------------------------------ render


def head_id(mesh_dir: str | os.PathLike[str] | None) -> str:
    """Names the head for the render cache: its folder and a digest of its files, so a changed
    head never shows an old picture."""
    from ..face.mesh import resolve_mesh_dir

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
    """:class:`~fapreview.app.ports.RenderPort` over :class:`fapreview.face.render.RenderService`,
    which is started on a helper thread: requests made before it is ready wait for it."""

    MODES = {"plain": "expression", "heatmap": "heatmap", "neutral": "pair"}

    def __init__(self, mesh_dir: str | os.PathLike[str] | None = None, *,
                 encode_png: bool = True) -> None:
        self.mesh_dir = None if mesh_dir is None else str(mesh_dir)
        self.encode_png = encode_png
        self._head: str | None = None
        self.service_ready: Future[Any] = Future()
        self._convert = ThreadPoolExecutor(1, thread_name_prefix="fapreview-encode")
        self._closed = False
        threading.Thread(target=self._start, name="fapreview-render-start", daemon=True).start()

    def _start(self) -> None:
        try:
            from ..face.render import RenderService
            service = RenderService(self.mesh_dir)
        except BaseException as err:  # noqa: BLE001 - every submit and the window will see it
            self.service_ready.set_exception(err)
        else:
            self.service_ready.set_result(service)

    @property
    def head(self) -> str:
        if self._head is None:
            self._head = head_id(self.mesh_dir)
        return self._head

    def submit(self, key: RenderKey) -> Future[Rendered]:
        if self._closed:
            raise RuntimeError("the render service is closed")
        out: Future[Rendered] = Future()
        self.service_ready.add_done_callback(lambda f: self._submit_now(f, key, out))
        return out

    def _submit_now(self, ready: Future[Any], key: RenderKey, out: Future[Rendered]) -> None:
        try:
            from ..face.render import RenderRequest
            service = ready.result()
            request = RenderRequest(values=key.values, view=key.view, size=key.size,
                                    mode=self.MODES[key.mode])
            future = service.submit(request)
        except BaseException as err:  # noqa: BLE001 - handed to the queue
            out.set_exception(err)
            return
        future.add_done_callback(lambda f: self._hand_over(f, out))

    def _hand_over(self, done: Future[Any], out: Future[Rendered]) -> None:
        try:
            self._convert.submit(self._finish, done, out)
        except RuntimeError as err:  # the pool is shut down: the app is closing
            out.set_exception(err)

    def _finish(self, done: Future[Any], out: Future[Rendered]) -> None:
        try:
            result = done.result()
            image = qimage_of(result.image)
            png = result.png() if self.encode_png else None
        except BaseException as err:  # noqa: BLE001
            out.set_exception(err)
        else:
            out.set_result(Rendered(image, png))

    def cannot_show(self) -> dict[int, str]:
        """FAP -> why this head cannot show it (tongue, pupils...), once the service is up (the
        face builds the head's rig once; this reads the same cached rig)."""
        if not (self.service_ready.done() and self.service_ready.exception() is None):
            return {}
        return dict(self.service_ready.result().unsupported(self.mesh_dir))

    def from_png(self, png: bytes) -> Rendered:
        image = QImage()
        image.loadFromData(png, "PNG")
        image = image.convertToFormat(QImage.Format.Format_RGB888)
        return Rendered(image, None)

    def close(self) -> None:
        self._closed = True
        self._convert.shutdown(wait=False, cancel_futures=True)
        if self.service_ready.done() and self.service_ready.exception() is None:
            self.service_ready.result().close()
