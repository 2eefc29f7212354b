"""The review's player: the sample on screen played as the onset-apex-offset expression that the
animated `.fap` export writes (Play/Pause with P, loop, a scrubber, frame and time), its frame rate
and durations as options, and "Save clip..." (MP4, GIF or PNG frames).

Display and timing only: the frames, which are ready and which is due come from
:class:`~fapreview.app.model.player.Player`; frames are rendered by the render queue (the window
asks for :meth:`Playback.keys`) and shown from its cache by a Qt timer set to each frame's due
time, so nothing waits on the GUI thread.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from concurrent.futures import Future

from PySide6.QtCore import QObject, Qt, QTimer, Signal
from PySide6.QtWidgets import (QCheckBox, QDoubleSpinBox, QFileDialog, QHBoxLayout, QLabel,
                               QProgressBar, QPushButton, QSlider, QSpinBox, QVBoxLayout, QWidget)

from ...core.animation import MAX_FPS, Timing
from ..model.controller import ReviewController
from ..model.messages import message_for
from ..model.player import Player
from ..model.ports import RenderKey, RenderPort
from ..model.render_queue import RenderQueue
from .errors import ErrorChannel
from .face_view import FaceView

CLIP_FILTERS = "MP4 video (*.mp4);;Animated GIF (*.gif);;Folder of PNG frames (*)"


class PlayerBar(QWidget):
    """Play/Pause, loop, scrubber, the frame line, the timing options and Save clip."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.play_button = QPushButton("Play (P)")
        self.play_button.setObjectName("play")
        self.loop = QCheckBox("loop")
        self.loop.setObjectName("loop")
        self.loop.setChecked(True)
        self.scrubber = QSlider(Qt.Orientation.Horizontal)
        self.scrubber.setObjectName("scrubber")
        self.frame_text = QLabel("nothing to play")
        self.frame_text.setObjectName("frameText")
        self.fps = QSpinBox()
        self.fps.setRange(1, min(MAX_FPS, 120))
        self.fps.setObjectName("fps")
        self.phases = {name: QDoubleSpinBox() for name in ("onset", "apex", "offset")}
        for name, box in self.phases.items():
            box.setRange(0.0, 10.0)
            box.setSingleStep(0.1)
            box.setSuffix(" s")
            box.setObjectName(name)
        self.save_button = QPushButton("Save clip...")
        self.save_button.setObjectName("saveClip")
        self.clip_progress = QProgressBar()  # shown while a clip renders: it may take minutes
        self.clip_progress.setObjectName("clipProgress")
        self.clip_progress.setFormat("saving the clip: %v/%m renders")
        self.clip_progress.hide()
        for w in (self.play_button, self.loop, self.scrubber, self.save_button):
            w.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.show_timing(Timing())
        top = QHBoxLayout()
        top.addWidget(self.play_button)
        top.addWidget(self.loop)
        top.addWidget(self.scrubber, 1)
        top.addWidget(self.frame_text)
        options = QHBoxLayout()
        options.addWidget(QLabel("fps"))
        options.addWidget(self.fps)
        for name, box in self.phases.items():
            options.addWidget(QLabel(name))
            options.addWidget(box)
        options.addStretch(1)
        options.addWidget(self.clip_progress)
        options.addWidget(self.save_button)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addLayout(top)
        layout.addLayout(options)

    def show_timing(self, timing: Timing) -> None:
        self.fps.blockSignals(True)
        self.fps.setValue(timing.fps)
        self.fps.blockSignals(False)
        for name, value in (("onset", timing.onset), ("apex", timing.apex),
                            ("offset", timing.offset)):
            self.phases[name].blockSignals(True)
            self.phases[name].setValue(value)
            self.phases[name].blockSignals(False)

    def timing(self) -> Timing:
        """The options as the core's Timing (which checks them)."""
        return Timing(int(self.fps.value()), *(float(b.value()) for b in self.phases.values()))

    def show_player(self, player: Player) -> None:
        view = player.view()
        self.play_button.setText("Pause (P)" if view.playing else "Play (P)")
        self.frame_text.setText(view.text)
        self.scrubber.blockSignals(True)
        self.scrubber.setRange(0, max(view.n_frames - 1, 0))
        self.scrubber.setValue(view.position)
        self.scrubber.blockSignals(False)
        self.loop.blockSignals(True)
        self.loop.setChecked(view.loop)
        self.loop.blockSignals(False)


class Playback(QObject):
    """The player model, its bar and its timer, over the review's face view and render queue."""

    changed = Signal()  # the frames wanted changed: the window asks the queue again
    clipSaved = Signal(str)  # the path a clip was written to
    clipProgress = Signal(int, int)  # (renders done, renders in all) of the clip being saved

    def __init__(self, controller: ReviewController, queue: RenderQueue, face: FaceView,
                 render: RenderPort | None, errors: ErrorChannel,
                 post: Callable[[Callable[[], None]], None],
                 clock: Callable[[], float] = time.perf_counter,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.controller, self.queue, self.face = controller, queue, face
        self.render, self.errors, self._post, self.clock = render, errors, post, clock
        self.player = Player()
        self.bar = PlayerBar()
        self.bar.setObjectName("playerBar")
        self.timer = QTimer(self)
        self.timer.setSingleShot(True)
        self.timer.setTimerType(Qt.TimerType.PreciseTimer)
        self.timer.timeout.connect(self._tick)
        self.bar.play_button.clicked.connect(errors.guard(self.toggle))
        self.bar.loop.toggled.connect(errors.guard(self._set_loop))
        self.bar.scrubber.valueChanged.connect(errors.guard(self.seek))
        self.bar.fps.valueChanged.connect(errors.guard(self._timing_changed))
        for box in self.bar.phases.values():
            box.valueChanged.connect(errors.guard(self._timing_changed))
        self.bar.save_button.clicked.connect(errors.guard(self.ask_save_clip))
        self.shown: list[tuple[int, float]] = []  # (frame, clock) as painted: the bench reads it

    # -- the model -----------------------------------------------------------------------------

    def follow(self) -> None:
        """Load the sample on screen (a move, a new view): stopped at frame 0, the still shown."""
        c = self.controller
        target = c.current_target
        if target is None:
            self.player.load({}, c.display.view, c.display.main_size, None)
        else:
            self.player.load(c.plan.shown_values(target), c.display.view, c.display.main_size,
                             c.plan.key_for(target, heatmap=False))
        if not self.player.playing:
            self.timer.stop()
        self._mark_cached()
        self.bar.show_player(self.player)

    def _mark_cached(self) -> None:
        for key in dict.fromkeys(self.player.frames):
            if self.queue.cached(key) is not None:
                self.player.mark_ready(key)

    @property
    def showing(self) -> bool:
        """The face shows the player's frame (it was played or scrubbed on this sample)."""
        return self.player.active and not self.controller.display.neutral

    def face_key(self) -> RenderKey | None:
        return self.player.shown_key() if self.showing else None

    def keys(self) -> list[RenderKey]:
        """The frames still to render, most urgent first (none until asked to play)."""
        return self.player.render_keys() if self.player.active else []

    def offer(self, key: RenderKey, image: object) -> None:
        """A finished render: one of the clip's frames is ready (the bar says how many)."""
        if self.player.mark_ready(key):
            self.bar.show_player(self.player)
            if self.showing and key == self.player.shown_key():
                self._show_frame()

    # -- input ---------------------------------------------------------------------------------

    def toggle(self) -> None:
        was_active = self.player.active
        self.player.toggle(self.clock())
        if not was_active:
            self._mark_cached()
            self.changed.emit()  # the frames are wanted from now on
        self._show_frame()
        self._schedule()

    def seek(self, frame: int) -> None:
        was_active = self.player.active
        self.player.seek(frame, self.clock())
        if not was_active:
            self._mark_cached()
            self.changed.emit()
        self._show_frame()
        self._schedule()

    def _set_loop(self, on: bool) -> None:
        self.player.set_loop(on)

    def _timing_changed(self, _value: object = None) -> None:
        self.player.set_timing(self.bar.timing())
        self.timer.stop()
        self.follow()
        self.changed.emit()

    # -- playing ------------------------------------------------------------------------------

    def _schedule(self) -> None:
        """The timer fires when the next frame is due (rounded up: never early)."""
        due = self.player.next_due()
        if due is None:
            self.timer.stop()
            return
        self.timer.start(max(0, math.ceil((due - self.clock()) * 1000)))

    def _tick(self) -> None:
        with self.errors.reporting():
            self.player.tick(self.clock())
            self._show_frame()
            self._schedule()

    def _show_frame(self) -> None:
        self.bar.show_player(self.player)
        key = self.face_key()
        if key is None:
            return
        hit = self.queue.cached(key)
        if hit is None:
            return
        if self.face.wanted != key or not self.face.showing_wanted:
            self.face.want(key)
            self.face.offer(key, hit.image)
        self.shown.append((self.player.position, self.clock()))

    # -- clips ---------------------------------------------------------------------------------

    def ask_save_clip(self) -> None:
        path, _ = QFileDialog.getSaveFileName(self.bar, "Save the clip", "clip.mp4", CLIP_FILTERS)
        if path:
            self.save_clip(path)

    def save_clip(self, path: str) -> Future[str]:
        """Write the sample on screen as a clip with the player's timing, in the background."""
        c = self.controller
        target = c.current_target
        if target is None:
            raise RuntimeError("nothing to save yet: generate candidates first")
        if self.render is None:
            raise RuntimeError("rendering is unavailable, so no clip can be made")
        self._clip_progress(0, 0)
        future = self.render.save_clip(
            c.plan.key_for(target, heatmap=False), self.player.timing, path,
            lambda done, total: self._post(lambda: self._clip_progress(done, total)))
        future.add_done_callback(lambda f: self._post(lambda: self._clip_done(f)))
        return future

    def _clip_progress(self, done: int, total: int) -> None:
        bar = self.bar.clip_progress
        bar.setRange(0, total)  # 0, 0: busy, before the first render is counted
        bar.setValue(done)
        bar.show()
        self.clipProgress.emit(done, total)

    def _clip_done(self, future: Future[str]) -> None:
        self.bar.clip_progress.hide()
        try:
            path = future.result()
        except Exception as err:  # said through the channel
            self.errors.report(message_for(err), "Save clip failed")
            return
        self.clipSaved.emit(path)
