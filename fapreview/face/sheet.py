"""Labelled contact sheets: one row per candidate, one column per Gaussian sample, the neutral
face first, so that an expert sees at a glance how much the samples of a candidate differ.

No OpenGL here: the images come from a :class:`~fapreview.face.render.RenderService` (or, with
``workers=2``, half of them from a second process that renders ahead), and are laid out with PIL.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .render import RenderRequest, RenderResult, RenderService

LABEL_H = 22
MARGIN = 6


@dataclass(frozen=True)
class SheetRow:
    """One candidate: its label and the FAP values of each of its samples."""

    label: str
    samples: tuple[Mapping[int, int], ...]


def _requests(rows: Sequence[SheetRow], size: int, view: str, mesh_dir: str | None,
              wrinkles: bool = True) -> list[RenderRequest]:
    reqs = [RenderRequest.of({}, size=size, view=view, mesh_dir=mesh_dir, label="neutral")]
    for row in rows:
        for k, values in enumerate(row.samples):
            reqs.append(RenderRequest.of(values, size=size, view=view, mesh_dir=mesh_dir,
                                         label=f"{row.label} s{k + 1}", wrinkles=wrinkles))
    return reqs


# ----------------------------------------------------------------------- second render process
_worker_service: RenderService | None = None


def _worker_init(mesh_dir: str | None) -> None:
    global _worker_service
    _worker_service = RenderService(mesh_dir)


def _worker_render(req: RenderRequest) -> np.ndarray:
    assert _worker_service is not None
    return _worker_service.render(req).image


def _worker_ping() -> int:
    return os.getpid()


class AheadWorker:
    """A second process with its own render service, for rendering ahead on another core.

    Starting it costs about a second (imports, GL context), so the app should start it once and
    keep it; ``submit`` returns a future of the image array.
    """

    def __init__(self, mesh_dir: str | None = None) -> None:
        ctx = multiprocessing.get_context("spawn")  # never fork a process holding a GL context
        self._pool = cf.ProcessPoolExecutor(max_workers=1, mp_context=ctx, initializer=_worker_init,
                                            initargs=(mesh_dir,))
        self._pool.submit(_worker_ping).result()

    def submit(self, req: RenderRequest) -> cf.Future:
        return self._pool.submit(_worker_render, req)

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> AheadWorker:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def render_all(service: RenderService, requests: Sequence[RenderRequest],
               ahead: AheadWorker | None = None) -> list[np.ndarray]:
    """Images for ``requests`` in order; with ``ahead`` every second one is made by the other
    process while this one renders the rest."""
    futures: list[cf.Future] = []
    for k, req in enumerate(requests):
        if ahead is not None and k % 2 == 1:
            futures.append(ahead.submit(req))
        else:
            futures.append(service.submit(req))
    out = []
    for f in futures:
        r = f.result()
        out.append(r.image if isinstance(r, RenderResult) else r)
    return out


def contact_sheet(service: RenderService, rows: Sequence[SheetRow], *, title: str = "",
                  size: int = 256, view: str = "front", mesh_dir: str | None = None,
                  ahead: AheadWorker | None = None, wrinkles: bool = True) -> np.ndarray:
    """The sheet as an RGB array: the neutral face in the first column of the first row, then
    each candidate's samples in its row, each image labelled."""
    from PIL import Image, ImageDraw

    reqs = _requests(rows, size, view, mesh_dir, wrinkles)
    images = render_all(service, reqs, ahead)
    n_cols = 1 + max((len(r.samples) for r in rows), default=0)
    n_rows = max(1, len(rows))
    cell_w, cell_h = size + MARGIN, size + LABEL_H + MARGIN
    top = LABEL_H + MARGIN if title else 0
    sheet = Image.new("RGB", (n_cols * cell_w + MARGIN, top + n_rows * cell_h + MARGIN), (245, 245, 245))
    draw = ImageDraw.Draw(sheet)
    if title:
        draw.text((MARGIN, MARGIN), title, fill=(0, 0, 0))

    def put(img: np.ndarray, label: str, row: int, col: int) -> None:
        x, y = MARGIN + col * cell_w, top + MARGIN + row * cell_h
        draw.text((x + 2, y + 4), label, fill=(0, 0, 0))
        sheet.paste(Image.fromarray(img), (x, y + LABEL_H))

    put(images[0], reqs[0].label, 0, 0)
    k = 1
    for r, row in enumerate(rows):
        for c in range(len(row.samples)):
            put(images[k], reqs[k].label, r, c + 1)
            k += 1
    return np.asarray(sheet)
