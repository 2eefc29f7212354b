"""The study mode: a full-screen window that shows one face at a time, and nothing else, to one
reviewer taking a recognition study. In the blind phase no word, no trace and no FAP table: the
face (a still, or the animated clip playing in a loop), the question, the choices with their keys,
the progress. Display only: every decision is :class:`~fapreview.app.model.study_session.StudySession`'s.

Keys: 1-9 and 0 pick; Backspace takes the last key back (or brings back the last blind answer to
correct it); Esc leaves, and the next start resumes where the reviewer was (every answer is stored
before the next face appears).
"""

from __future__ import annotations

import time

from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtGui import QCloseEvent, QFont, QKeyEvent
from PySide6.QtWidgets import (QHBoxLayout, QLabel, QProgressBar, QPushButton, QSizePolicy,
                               QVBoxLayout, QWidget)

from ..model.ports import RenderKey, Rendered, RenderPort
from ..model.render_queue import RenderQueue
from ..model.study_session import StudySession
from .errors import ErrorChannel
from .face_view import FaceView
from .poster import Poster

HELP = "Keys: the number of your answer · Backspace: back (or correct your last answer) · " \
       "Esc: leave (every answer is stored; you resume where you were)"


class StudyWindow(QWidget):
    """One reviewer's study, full screen (``show_study``) or in a window (tests)."""

    answered = Signal()  # an answer was stored and the next face is up
    closed = Signal()

    def __init__(self, session: StudySession, render: RenderPort | None,
                 errors: ErrorChannel, parent: QWidget | None = None) -> None:
        super().__init__(parent, Qt.WindowType.Window)
        self.session = session
        self.errors = errors
        self.setObjectName("studyWindow")
        self.setWindowTitle(f"fapreview study: {session.state.info.name}")
        self.setStyleSheet("QWidget#studyWindow { background: #202124; } QLabel { color: #e8eaed; }")
        self.poster = Poster(self)
        self.queue = RenderQueue(render, self.poster.post)
        self._build()
        self.timer = QTimer(self)  # a clip plays on the event loop, frame by frame
        self.timer.timeout.connect(self._tick)
        session.subscribe(self._on_changed)
        self._on_changed({"trial"})

    def _build(self) -> None:
        self.progress_text = QLabel("")
        self.progress_text.setObjectName("studyProgress")
        self.bar = QProgressBar()
        self.bar.setTextVisible(False)
        self.bar.setMaximumHeight(8)
        self.face = FaceView(minimum=256)
        self.face.setObjectName("studyFace")
        self.prompt = QLabel("")
        self.prompt.setObjectName("studyPrompt")
        self.prompt.setAlignment(Qt.AlignmentFlag.AlignCenter)
        font = QFont(self.prompt.font())
        font.setPointSize(font.pointSize() + 6)
        self.prompt.setFont(font)
        self.picked = QLabel("")
        self.picked.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.choices = QHBoxLayout()
        self.buttons: list[QPushButton] = []
        hint = QLabel(HELP)
        hint.setAlignment(Qt.AlignmentFlag.AlignCenter)
        layout = QVBoxLayout(self)
        for widget in (self.progress_text, self.bar):
            layout.addWidget(widget)
        layout.addWidget(self.face, 1)
        layout.addWidget(self.prompt)
        layout.addLayout(self.choices)
        layout.addWidget(self.picked)
        layout.addWidget(hint)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)

    # -- model to widgets ----------------------------------------------------------------------

    def _on_changed(self, what: set[str]) -> None:
        s = self.session
        done, total, words = s.progress()
        self.progress_text.setText(words)
        self.bar.setRange(0, max(total, 1))
        self.bar.setValue(done)
        self.prompt.setText(s.prompt())
        self.picked.setText(s.picked_text())
        self._show_choices()
        if "trial" in what:
            self.face.want(s.face_key(), "Rendering...")
            if s.done:
                self.face.set_message("All done: thank you.")
            self._request()
            if s.clip and not s.done:
                self.timer.start(max(1, 1000 // s.state.info.timing.fps))
            else:
                self.timer.stop()

    def _show_choices(self) -> None:
        for b in self.buttons:
            self.choices.removeWidget(b)
            b.deleteLater()
        self.buttons = []
        for key, text in self.session.options():
            b = QPushButton(f"{key}   {text}")
            b.setObjectName(f"choice_{key}")
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)
            b.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
            b.setMinimumHeight(40)
            b.clicked.connect(lambda _c=False, k=key: self._press(k))
            self.choices.addWidget(b)
            self.buttons.append(b)

    def _request(self) -> None:
        if self.queue.unavailable is not None:
            self.face.set_message("Rendering is unavailable here: " + (self.queue.unavailable or
                                  "no renderer") + ". Close the study and tell the lead.")
            return
        self.queue.want(self.session.render_keys(), self._on_render,
                        lambda _k, err: self.errors.report(err, "Rendering failed"))

    def _on_render(self, key: RenderKey, rendered: Rendered) -> None:
        s = self.session
        if s.clip and s.player.mark_ready(key):
            shown = s.player.shown_key()
            if shown is not None and shown != self.face.wanted:
                self.face.want(shown)
            if shown == key:
                self.face.offer(key, rendered.image)
            return
        self.face.offer(key, rendered.image)

    def _tick(self) -> None:
        s = self.session
        s.player.tick(time.monotonic())
        shown = s.player.shown_key()
        if shown is not None and shown != self.face.wanted:
            self.face.want(shown)
            hit = self.queue.cached(shown)
            if hit is not None:
                self.face.offer(shown, hit.image)

    # -- keys ----------------------------------------------------------------------------------

    def _press(self, key: str) -> None:
        before = self.session.trial
        with self.errors.reporting("The answer was not stored"):
            if self.session.press(key) and self.session.trial is not before:
                self.answered.emit()

    def keyPressEvent(self, event: QKeyEvent) -> None:
        text = event.text()
        if event.key() == Qt.Key.Key_Escape:
            self.close()
        elif event.key() == Qt.Key.Key_Backspace:
            with self.errors.reporting():
                self.session.back()
        elif len(text) == 1 and text.isdigit():
            self._press(text)
        else:
            super().keyPressEvent(event)

    def closeEvent(self, event: QCloseEvent) -> None:
        # every answer is stored as it is given: nothing to save
        self.timer.stop()
        self.queue.close()
        super().closeEvent(event)
        self.closed.emit()
