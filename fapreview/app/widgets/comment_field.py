"""The comment field under the face, bound to the sample on screen: what is typed is that
sample's draft (the controller's :class:`~fapreview.app.model.comments.CommentBook`), so moving
to another sample shows that one's draft, a verdict takes the draft of the sample it judges, and
an undo puts the undone verdict's comment back. Display only: the drafts live in the model."""

from __future__ import annotations

from PySide6.QtCore import QObject
from PySide6.QtWidgets import QAbstractSpinBox, QApplication, QComboBox, QLineEdit, QTextEdit

from ..model.controller import ReviewController


class CommentBinding:
    """Keeps ``field`` showing the current target's draft, and the draft what is typed."""

    def __init__(self, controller: ReviewController, field: QLineEdit) -> None:
        self.controller = controller
        self.field = field
        field.textEdited.connect(self._typed)

    def _typed(self, text: str) -> None:
        self.controller.comments.set_draft(self.controller.current_target, text)

    def show(self) -> None:
        """The current target's draft in the field (left alone when it already says so, so that
        typing is never disturbed)."""
        c = self.controller
        draft = c.comments.draft(c.current_target)
        if self.field.text() != draft:
            self.field.setText(draft)


def is_typing(obj: QObject | None = None) -> bool:
    """A text field (the comment, a search, a spin box) has the keyboard, or is where this key
    goes: the window's single-key shortcuts then leave the key to it."""
    def text(w: object) -> bool:
        return isinstance(w, (QLineEdit, QTextEdit, QAbstractSpinBox)) or \
            (isinstance(w, QComboBox) and w.isEditable())
    return text(QApplication.focusWidget()) or text(obj)
