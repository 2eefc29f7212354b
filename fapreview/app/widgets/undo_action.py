"""Ctrl+Z of a review window, which undoes what the tab on screen shows: in the Correct tab the
editor's own newest edit (never a verdict), in the review and the compare grid the reviewer's
latest verdict, named before and after (what, on which face, when: the controller's
:mod:`~fapreview.app.model.undoing`), and asked first when it was not given in this window (the
command line's, another window's, yesterday's). Elsewhere (the Results tab) it undoes nothing and
says where it would.

Display and wiring only: which verdict an undo takes back is the store's, through the controller.
"""

from __future__ import annotations

from PySide6.QtWidgets import QMessageBox, QStatusBar, QTabWidget, QWidget

from ..model.controller import ReviewController
from ..model.undoing import PendingUndo, undo_words
from .editor_panel import EditorPanel
from .errors import ErrorChannel
from .question import ask


class UndoAction:
    """Ctrl+Z over the window's ``tabs``: ``verdict_tabs`` show verdicts, ``editor`` corrects."""

    def __init__(self, controller: ReviewController, tabs: QTabWidget,
                 verdict_tabs: tuple[QWidget, ...], editor: EditorPanel, status: QStatusBar,
                 errors: ErrorChannel, host: QWidget) -> None:
        self.controller = controller
        self.tabs = tabs
        self.verdict_tabs = verdict_tabs
        self.editor = editor
        self.status = status
        self.errors = errors
        self.host = host
        #: The latest "undo this verdict?" question (None: none was asked in this window).
        self.question: QMessageBox | None = None

    def undo(self) -> None:
        tab = self.tabs.currentWidget()
        if tab is self.editor:
            self.status.showMessage(self.editor.undo(), 4000)
            return
        if tab not in self.verdict_tabs:
            self.status.showMessage("Ctrl+Z undoes a verdict in the Review and Compare tabs, "
                                    "where verdicts are shown (and an edit in the Correct tab)",
                                    5000)
            return
        pending = self.controller.undoing.pending()
        if pending is None:
            self.status.showMessage("nothing to undo", 4000)
        elif pending.here:
            self._undo(pending)
        else:
            self._ask(pending)

    def _ask(self, pending: PendingUndo) -> None:
        """A verdict not given in this window: named, and undone only if the reviewer says so."""
        words = undo_words(pending, self.controller.describe)
        self.question = ask(self.host, "Undo a verdict", f"Undo {words}?", "undoQuestion",
                            lambda: self._undo(pending), self.errors)

    def _undo(self, pending: PendingUndo) -> None:
        target = self.controller.undo(pending)
        if target is not None:
            said = f"undid {undo_words(pending, self.controller.describe)}"
        elif any(act.kind == "undo" for act in self.controller.session.outbox.acts):
            said = "your undo is kept, and sent once the store is back"
        else:
            said = "nothing to undo"
        self.status.showMessage(said, 6000)
