"""Benchmark of the review app (``python -m tools.bench_app``; ``make bench`` runs it too).

Not a timed test: figures measured side by side with a baseline in the same run, repeated and
interleaved, because the machines are shared and noisy. What it measures:

1. From the "next" key (Right) to the next sample's render painted in the review, when it was
   rendered ahead (target < 100 ms). Baseline: painting an image already in memory into the same
   kind of widget in a bare window (Qt's floor). Also shown: "next" when the sample was *not*
   rendered ahead (the cache cleared), which is what rendering ahead saves.
2. From starting ``python -m fapreview.app`` to its first render on screen (target < 3 s), wall
   clock from process spawn. Baseline: a bare process that imports Qt, starts the same render
   service, renders the neutral head and paints it in a QLabel (no store, no window contents).
3. In the correction editor, from moving open_jaw's range slider (the sample's value moves with
   it, at its place in the distribution) to the corrected face painted, with the handle held
   (128 px renders): median and p90 (target <= 100 ms median). Baseline: the same bare repaint
   as in 1. ``tools/bench_editor.py`` measures it alone, beside bare renders.
4. Playback once every frame is cached, at 25 fps: frames shown late (more than one frame
   interval after they were due) or skipped, per second, on the Qt event loop (target <= 1).

Qt runs offscreen unless a display is given (DISPLAY with QT_QPA_PLATFORM=xcb).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")


def _ms(xs: list[float]) -> str:
    return f"median {statistics.median(xs) * 1000:.1f} ms (min {min(xs) * 1000:.1f}, " \
           f"max {max(xs) * 1000:.1f}, n={len(xs)})"


def _wait(app, cond, timeout: float = 30.0) -> None:
    deadline = time.perf_counter() + timeout
    while not cond():
        app.processEvents()
        if time.perf_counter() > deadline:
            raise TimeoutError("the app did not get there in time")
        time.sleep(0.0005)


def _wait_started(render, timeout: float = 60.0) -> None:
    """Until the render service is up (its port says so from its start thread)."""
    done = threading.Event()
    render.when_started(lambda error: done.set())
    if not done.wait(timeout):
        raise TimeoutError("the render service did not start in time")


def _idle(window, controller) -> bool:
    """The background batch is done and what the review wants is rendered."""
    done, total = window.queue.progress
    return done == total and all(window.queue.cached(k) is not None
                                 for k in controller.plan.main_keys())


# ----------------------------------------------------------------------------- 1. next key


class _NextKey:
    """Figure 1 in named steps: the review window over a fresh database with 4 candidates x 9
    samples rendered, a bare window with the same face widget beside it, then the two loops."""

    def __init__(self) -> None:
        from PySide6.QtWidgets import QApplication

        from fapreview.app.adapters.render import RenderAdapter
        from fapreview.app.adapters.store import StoreAdapter
        from fapreview.app.model.controller import ReviewController
        from fapreview.app.widgets.errors import ErrorChannel
        from fapreview.app.widgets.window import MainWindow
        from fapreview.core.lexicon import load_lexicon
        from fapreview.core.library import load_library

        self.app = QApplication.instance() or QApplication([])
        self.tmp = tempfile.TemporaryDirectory()
        self.store = StoreAdapter.open(Path(self.tmp.name) / "bench.sqlite3")
        self.render = RenderAdapter()
        _wait_started(self.render)
        self.controller = ReviewController(load_lexicon(), load_library(), self.store, "bench")
        self.window = MainWindow(self.controller, self.render, ErrorChannel())
        self.painted: dict[str, tuple[object, float]] = {}  # each view's latest picture, and when
        self.window.face.painted.connect(lambda key: self._mark("app", key))

    def _mark(self, view: str, key: object) -> None:
        self.painted[view] = (key, time.perf_counter())

    def _wait_painted(self, view: str, key: object, timeout: float = 30.0) -> float:
        _wait(self.app, lambda: self.painted.get(view, (None,))[0] == key, timeout)
        return self.painted[view][1]

    def show_request(self, term: str, samples: int) -> None:
        """Show the window, active, with a request for ``term`` filled in (not generated yet)."""
        window = self.window
        window.show()
        window.activateWindow()
        _wait(self.app, window.isActiveWindow, 10)
        window.form.set_term(term)
        window.form.samples.setValue(samples)

    def generate(self) -> None:
        """Show the window and render every sample in the background, as after Generate."""
        window = self.window
        self.show_request("depressed", 9)
        window.generate()  # 4 candidates x 9 samples, rendered in the background
        _wait(self.app, lambda: _idle(window, self.controller), 120)

    def bare_window(self) -> None:
        """The baseline window: the same widget, an image already in memory."""
        from PySide6.QtCore import Qt
        from PySide6.QtGui import QImage
        from PySide6.QtWidgets import QMainWindow

        from fapreview.app.widgets.face_view import FaceView

        self.bare = QMainWindow()
        self.bare.setAttribute(Qt.WidgetAttribute.WA_ShowWithoutActivating)  # keys stay with review
        self.view = FaceView()
        self.view.painted.connect(lambda key: self._mark("bare", key))
        self.bare.setCentralWidget(self.view)
        self.bare.resize(self.window.face.size())
        self.bare.show()
        c = self.controller
        first = self.window.queue.cached(c.plan.key_for(c.targets[0]))
        assert first is not None, "the first face is rendered before the benchmark starts"
        self.image = first.image
        self.other = QImage(self.image)
        self.other.fill(0)

    def ahead_and_baseline(self, steps: int) -> tuple[list[float], list[float]]:
        """The "next" key on samples rendered ahead, interleaved with bare repaints."""
        from PySide6.QtCore import Qt
        from PySide6.QtTest import QTest

        window, c = self.window, self.controller
        ahead: list[float] = []
        baseline: list[float] = []
        for i in range(steps):
            if not window.isActiveWindow():
                window.activateWindow()
                _wait(self.app, window.isActiveWindow, 10)
            assert c.position is not None, "on a sample"
            want = c.plan.key_for(c.targets[c.position + 1])
            assert window.queue.cached(want) is not None
            t0 = time.perf_counter()
            QTest.keyClick(window.face, Qt.Key.Key_Right)
            ahead.append(self._wait_painted("app", want) - t0)
            baseline.append(self._bare_repaint(i))
            self.app.processEvents()
        return ahead, baseline

    def not_ahead(self, steps: int) -> list[float]:
        """The "next" key with nothing rendered ahead: nothing cached in memory or in the store."""
        from PySide6.QtCore import Qt
        from PySide6.QtTest import QTest

        window, c = self.window, self.controller
        window.queue._cache.clear()
        window.queue.cache = None
        c.plan.ahead = 0
        cold: list[float] = []
        for _ in range(steps):
            c.go(-1 if c.position else 1)  # settle on a sample
            _wait(self.app, lambda: _idle(window, c), 30)
            assert c.position is not None, "on a sample"
            want = c.plan.key_for(c.targets[c.position + 1])
            window.queue._cache.pop(want, None)
            window.face.setFocus()
            t0 = time.perf_counter()
            QTest.keyClick(window.face, Qt.Key.Key_Right)
            cold.append(self._wait_painted("app", want) - t0)
            window.queue._cache.clear()
        return cold

    def _bare_repaint(self, i: int) -> float:
        from fapreview.app.model.ports import RenderKey

        key = RenderKey(((i, 1),))
        t0 = time.perf_counter()
        self.view.want(key)
        self.view.offer(key, self.other if i % 2 else self.image)
        return self._wait_painted("bare", key) - t0

    def slider(self, steps: int) -> tuple[list[float], list[float]]:
        """Open_jaw's slider moved in the editor, handle held, interleaved with bare repaints."""
        window = self.window
        window.tabs.setCurrentWidget(window.review)
        window.correct()
        panel = window.editor
        panel.corrected.painted.connect(lambda key: self._mark("editor", key))
        row = panel.rows[3]
        assert panel.editor is not None, "the editor is open"
        lo, hi = panel.editor.ranges[3]
        row.dragging.emit(True)
        moved: list[float] = []
        baseline: list[float] = []
        for i in range(steps):
            value = hi + 5 * (i + 1)  # a new face every time: nothing comes from a cache
            t0 = time.perf_counter()
            row.slider.setValue((lo, value))  # the sample's value moves with its range (its z)
            moved.append(self._wait_painted("editor", panel.corrected.wanted) - t0)
            baseline.append(self._bare_repaint(1000 + i))
            self.app.processEvents()
        row.dragging.emit(False)
        return moved, baseline

    def playback(self, seconds: float = 4.0) -> tuple[float, int, int]:
        """Play a clip of ``seconds`` (mostly apex) once all its frames are cached; frames shown
        late or never, per second."""
        from fapreview.core.animation import Timing

        window = self.window
        window.tabs.setCurrentWidget(window.review)
        pb = window.playback
        pb.bar.loop.setChecked(False)
        pb.bar.phases["apex"].setValue(seconds - 1.0)
        window.play()
        _wait(self.app, lambda: pb.player.all_ready, 120)
        if pb.player.playing:  # pause (on a loaded machine the clip may have ended already)
            window.play()
        pb.seek(0)
        pb.shown.clear()
        t = pb.player.timing
        assert t == Timing(25, 0.5, seconds - 1.0, 0.5), t
        window.play()
        start = pb.player._start
        assert start is not None, "playing"
        _wait(self.app, lambda: not pb.player.playing, seconds * 3)
        first: dict[int, float] = {}
        for frame, when in pb.shown:
            first.setdefault(frame, when)
        late = sum(1 for i in range(t.n_frames)
                   if i not in first or first[i] - (start + i / t.fps) > 1 / t.fps)
        duration = t.n_frames / t.fps
        return late / duration, late, t.n_frames

    def close(self) -> None:
        """Tear the Qt objects down now, while the interpreter is whole (not at its exit)."""
        import gc

        self.window.close()
        self.bare.close()
        self.render.close()
        self.store.close()
        self.tmp.cleanup()
        self.window.queue._cache.clear()
        for w in (self.window, self.bare):
            w.deleteLater()
        self.app.processEvents()
        del self.window, self.bare, self.view, self.image, self.other
        gc.collect()


def _p90(xs: list[float]) -> float:
    return sorted(xs)[min(len(xs) - 1, int(round(0.9 * (len(xs) - 1))))]


def bench_next(steps: int = 30) -> int:
    from PySide6.QtWidgets import QApplication

    bench = _NextKey()
    bench.generate()
    bench.bare_window()
    ahead, baseline = bench.ahead_and_baseline(steps)
    moved, bare = bench.slider(steps)
    late_per_s, late, frames = bench.playback()
    cold = bench.not_ahead(min(steps, 5))
    print("1. 'next' key -> next sample painted in the review (512 px renders, Qt platform "
          f"{QApplication.platformName()})")
    print(f"   rendered ahead:           {_ms(ahead)}   target < 100 ms")
    print(f"   baseline (bare repaint):  {_ms(baseline)}")
    print(f"   not rendered ahead:       {_ms(cold)}")
    ratio = statistics.median(ahead) / statistics.median(baseline)
    saved = statistics.median(cold) / statistics.median(ahead)
    print(f"   ratio ahead / bare repaint = {ratio:.2f}; not-ahead / ahead = {saved:.1f}x")
    print("3. editor: open_jaw's slider moved -> corrected face painted (handle held: 128 px)")
    print(f"   slider move:              {_ms(moved)}, p90 {_p90(moved) * 1000:.1f} ms   "
          "target <= 100 ms median")
    print(f"   baseline (bare repaint):  {_ms(bare)}, p90 {_p90(bare) * 1000:.1f} ms")
    print("4. playback of a cached clip at 25 fps on the Qt event loop")
    print(f"   late or skipped frames:   {late_per_s:.2f} per second ({late} of {frames})   "
          "target <= 1")
    bench.close()
    ok = statistics.median(ahead) < 0.100 and statistics.median(moved) <= 0.100 \
        and late_per_s <= 1
    return 0 if ok else 1


# ------------------------------------------------------------------------- 2. start-up


BARE = r"""
import time, sys
t0 = time.perf_counter()
from fapreview.face.render import RenderService, RenderRequest
from PySide6.QtWidgets import QApplication, QLabel
from PySide6.QtGui import QImage, QPixmap
app = QApplication([])
svc = RenderService()
img = svc.render(RenderRequest()).image
h, w, _ = img.shape
label = QLabel()
label.setPixmap(QPixmap.fromImage(QImage(img.data, w, h, 3 * w, QImage.Format.Format_RGB888)))
painted = []
orig = label.paintEvent
def paint(ev):
    orig(ev)
    if not painted:
        painted.append(1)
        print("first render on screen", flush=True)
        from PySide6.QtCore import QTimer
        QTimer.singleShot(0, app.quit)
label.paintEvent = paint
label.show()
app.exec()
svc.close()
"""


def _time_to_line(cmd: list[str], needle: str) -> float:
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                            text=True, env=os.environ.copy())
    assert proc.stdout is not None
    seen = None
    for line in proc.stdout:
        if needle in line and seen is None:
            seen = time.perf_counter() - t0
    proc.wait(60)
    if seen is None:
        raise RuntimeError(f"{cmd[:4]} never printed {needle!r}")
    return seen


def bench_start(runs: int = 4) -> int:
    app_times: list[float] = []
    bare_times: list[float] = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(runs):
            db = Path(tmp) / f"start{i}.sqlite3"
            shot = Path(tmp) / f"start{i}.png"
            app_times.append(_time_to_line(
                [sys.executable, "-m", "fapreview.app", "--db", str(db), "--screenshot",
                 str(shot), "--timeout", "30"], "first render on screen"))
            bare_times.append(_time_to_line([sys.executable, "-c", BARE],
                                            "first render on screen"))
    print("2. process start -> first render on screen (wall clock from spawn)")
    print(f"   fapreview.app:                       {_ms(app_times)}   target < 3000 ms")
    print(f"   baseline (Qt + render service + one render in a QLabel): {_ms(bare_times)}")
    print(f"   ratio app / baseline = "
          f"{statistics.median(app_times) / statistics.median(bare_times):.2f}")
    return 0 if statistics.median(app_times) < 3.0 else 1


def main() -> int:
    print(f"Qt platform: {os.environ.get('QT_QPA_PLATFORM')}; {os.cpu_count()} CPUs")
    status = bench_next()
    status |= bench_start()
    return status


if __name__ == "__main__":
    sys.exit(main())
