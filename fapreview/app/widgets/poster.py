"""The one way from another thread to the GUI thread: the render queue's answers and the render
service's start arrive on helper threads, and Qt widgets may only be touched on the GUI thread."""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject, Qt, Signal


class Poster(QObject):
    """Hands a callable from any thread to the GUI thread (a queued signal)."""

    posted = Signal(object)

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.posted.connect(self._run, Qt.ConnectionType.QueuedConnection)

    def post(self, fn: Callable[[], None]) -> None:
        try:
            self.posted.emit(fn)
        except RuntimeError:  # the window is gone (closed while a render was on its way)
            pass

    @staticmethod
    def _run(fn: Callable[[], None]) -> None:
        fn()
