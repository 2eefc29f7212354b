"""The one error channel of the app: every failure the user can act on ends up here, once.

Widgets and the model raise :class:`FapreviewError` (whose ``str`` says what is wrong and what to
do); slots wrap their work in :meth:`ErrorChannel.reporting`; uncaught exceptions of any thread are
routed here too. The channel is connected to a non-modal message box once, by the window, so the
window stays usable after any error, and tests read :attr:`ErrorChannel.messages` instead of
clicking boxes.
"""

from __future__ import annotations

import sys
import threading
import traceback
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from types import TracebackType
from typing import Any

from PySide6.QtCore import QObject, Qt, Signal
from PySide6.QtWidgets import QMessageBox, QWidget

from ...core.errors import FapreviewError
from ..model.messages import message_for


class ErrorChannel(QObject):
    """Collects errors from any thread and shows them on the GUI thread."""

    raised = Signal(str, str)  # (title, message)

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.messages: list[str] = []
        self.box: QMessageBox | None = None  # the message box on screen, if one was opened
        self._parent_widget: QWidget | None = None
        self.raised.connect(self._record, Qt.ConnectionType.QueuedConnection)

    def report(self, err: BaseException | str, title: str = "fapreview") -> None:
        """Safe from any thread: the message is shown on the GUI thread."""
        text = err if isinstance(err, str) else message_for(err)
        if not isinstance(err, (str, FapreviewError)):
            traceback.print_exception(type(err), err, err.__traceback__, file=sys.stderr)
        self.raised.emit(title, text)

    def _record(self, title: str, text: str) -> None:
        self.messages.append(text)
        if self._parent_widget is not None:
            self._show(title, text)

    def show_in(self, widget: QWidget) -> None:
        """Connect the channel to a message box over ``widget`` (once, by the window)."""
        self._parent_widget = widget

    def _show(self, title: str, text: str) -> None:
        box = self.box
        if box is not None and box.isVisible():
            # One box at a time: messages that follow are appended, never stacked up as dialogs.
            box.setText(box.text() + "\n\n" + text)
            return
        box = QMessageBox(QMessageBox.Icon.Warning, title, text, QMessageBox.StandardButton.Ok,
                          self._parent_widget)
        box.setWindowModality(Qt.WindowModality.NonModal)
        box.setObjectName("errorBox")
        box.show()  # not open(): that makes it window-modal, and the window must stay usable
        self.box = box

    @contextmanager
    def reporting(self, title: str = "fapreview") -> Iterator[None]:
        """Run a slot's body; any exception is reported instead of escaping into Qt."""
        try:
            yield
        except Exception as err:  # the point of the channel
            self.report(err, title)

    def guard(self, fn: Callable[..., Any], title: str = "fapreview") -> Callable[..., None]:
        """``fn`` as a slot that reports instead of raising."""
        def slot(*args: Any) -> None:
            with self.reporting(title):
                fn(*args)
        return slot

    def install_hooks(self) -> None:
        """Uncaught exceptions of every thread come here too (PySide would otherwise print them and
        carry on, leaving the user no clue)."""
        def hook(kind: type[BaseException], err: BaseException, tb: TracebackType | None) -> None:
            if issubclass(kind, KeyboardInterrupt):
                sys.__excepthook__(kind, err, tb)
                return
            self.report(err)

        def thread_hook(args: threading.ExceptHookArgs) -> None:
            if args.exc_value is not None:
                self.report(args.exc_value)

        sys.excepthook = hook
        threading.excepthook = thread_hook
