"""Benchmark of the correction editor (``python -m tools.bench_editor``): from a range handle
moved to the corrected face on screen.

Not a timed test: the figures are taken side by side with a baseline in the same run, the two
interleaved step by step, because the machine is shared and noisy (the load is printed). What it
measures, on the real window over a fresh database with one sample of "depressed":

1. **drag**: open_jaw's range handle moved while held, each step a new range (so a new value of the
   sample, at its place in the distribution, and a face no cache holds), to the corrected face
   painted at the drag size (``editor_panel.DRAG_SIZE``, 128 px). Target: median <= 100 ms.
2. **release**: the handle let go, to the full-size (512 px) corrected face painted.
3. **baseline**: the same values rendered straight by the render port at the drag size (submit
   to finished image, no window, no queue): what the app adds to a bare render is the ratio; and
   at 512 px, what the editor's drag cost before it rendered smaller.

Qt runs offscreen unless a display is given (DISPLAY with QT_QPA_PLATFORM=xcb).
"""

from __future__ import annotations

import os
import statistics
import sys
import time

from fapreview.app.widgets.editor_panel import DRAG_SIZE
from tools.bench_app import _ms, _NextKey, _p90, _wait  # the same window and helpers (offscreen Qt)

#: The drag's target, from issue #19.
TARGET = 0.100


class _Editor(_NextKey):
    """The benchmark window of ``tools.bench_app`` with the editor open on the first sample of
    "depressed"."""

    def __init__(self) -> None:
        super().__init__()
        window = self.window
        self.show_request("depressed", 1)
        window.generate(confirmed=True)
        _wait(self.app, lambda: window.face.showing_wanted, 120)
        window.correct()
        self.panel = window.editor
        self.panel.corrected.painted.connect(lambda key: self._mark("editor", key))
        _wait(self.app, lambda: self.panel.corrected.showing_wanted, 60)

    def _until_painted(self, key: object) -> float:
        return self._wait_painted("editor", key)

    def _bare(self, key, size: int | None = None) -> float:
        """The same values straight from the render port (the baseline)."""
        from fapreview.app.model.ports import RenderKey

        t0 = time.perf_counter()
        self.render.submit(RenderKey(key.values, key.view, size or key.size, key.mode,
                                     None)).result(30)
        return time.perf_counter() - t0

    def run(self, steps: int) -> tuple[list[float], list[float], list[float], list[float]]:
        panel = self.panel
        assert panel.editor is not None, "the editor is open"
        row = panel.rows[3]
        lo, hi = panel.editor.ranges[3]
        drag: list[float] = []
        release: list[float] = []
        bare: list[float] = []
        full: list[float] = []
        for i in range(steps):
            row.dragging.emit(True)
            t0 = time.perf_counter()
            row.slider.setValue((lo, hi + 7 * (i + 1)))  # a new face every time
            key = panel.corrected.wanted
            drag.append(self._until_painted(key) - t0)
            t0 = time.perf_counter()
            row.dragging.emit(False)
            release.append(self._until_painted(panel.corrected.wanted) - t0)
            bare.append(self._bare(key))
            full.append(self._bare(key, 512))
            self.app.processEvents()
        return drag, release, bare, full

    def close(self) -> None:
        self.window.close()
        self.render.close()
        self.store.close()
        self.tmp.cleanup()
        self.window.deleteLater()
        self.app.processEvents()


def main(steps: int = 25) -> int:
    load = os.getloadavg()
    bench = _Editor()
    drag, release, bare, full = bench.run(steps)
    bench.close()
    print(f"Qt platform: {os.environ.get('QT_QPA_PLATFORM')}; {os.cpu_count()} CPUs; load "
          f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f} at the start, "
          f"{os.getloadavg()[0]:.2f} at the end")
    print("editor: open_jaw's range handle moved -> corrected face painted")
    print(f"  drag ({DRAG_SIZE} px):            {_ms(drag)}, p90 {_p90(drag) * 1000:.1f} ms   "
          f"target <= {TARGET * 1000:.0f} ms median")
    print(f"  release (512 px):         {_ms(release)}")
    print(f"  baseline (bare {DRAG_SIZE} px render of the same values): {_ms(bare)}")
    print(f"  bare 512 px render of the same values: {_ms(full)}")
    print(f"  ratio drag / bare render = {statistics.median(drag) / statistics.median(bare):.2f}; "
          f"drag / bare 512 px = {statistics.median(drag) / statistics.median(full):.2f}")
    return 0 if statistics.median(drag) <= TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
