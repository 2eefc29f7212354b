"""What the window says when Generate is asked for a request that is stored already: the store
refused it (its samples would be the same, seeds and all), and the expert may go to the stored
one. Non-modal, so the window stays usable, and kept by the window (``dialogs``) for tests."""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtWidgets import QMessageBox, QPushButton, QWidget

from ...core.review_terms import Target
from ..model.ports import AlreadyStoredError


class AlreadyStoredBox(QMessageBox):
    """The refusal, with "Go to it" (``go_button``) when the stored candidates are listed."""

    def __init__(self, err: AlreadyStoredError, go_to: Callable[[], None],
                 parent: QWidget | None = None) -> None:
        super().__init__(QMessageBox.Icon.Information, "Already stored", str(err),
                         QMessageBox.StandardButton.Close, parent)
        self.setObjectName("alreadyStored")
        self.go_button: QPushButton | None = None
        if err.target is not None:
            self.go_button = self.addButton("Go to it", QMessageBox.ButtonRole.AcceptRole)
            self.go_button.clicked.connect(go_to)
            self.setDefaultButton(self.go_button)

    @classmethod
    def offer(cls, err: AlreadyStoredError, go_to: Callable[[Target], None],
              parent: QWidget | None = None) -> AlreadyStoredBox:
        """Open the box over ``parent``; "Go to it" calls ``go_to`` with the stored request's
        first sample."""
        box = cls(err, lambda: go_to(err.target) if err.target is not None else None, parent)
        box.open()
        return box
