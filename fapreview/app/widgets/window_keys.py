"""The review window's own keys, caught before any widget sees them: Space held for the neutral
face, Escape out of the comment field, Enter in the compare grid to enlarge the chosen face. Apart
from the window so that the window stays the composition of its parts."""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import QEvent, QObject, Qt
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import QWidget

from .comment_field import is_typing

if TYPE_CHECKING:
    from .window import MainWindow


def filter_key(window: MainWindow, obj: QObject, event: QEvent) -> bool:
    """Whether ``event`` (sent to ``obj``) was one of the window's keys, and handled: Space held
    for the neutral face (press and release; auto-repeats swallowed), unless a text field has the
    keyboard; Escape from the comment field back to the face; Enter in the grid."""
    kind = event.type()
    if kind not in (QEvent.Type.KeyPress, QEvent.Type.KeyRelease) or not isinstance(event, QKeyEvent):
        return False
    mine = isinstance(obj, QWidget) and obj.window() is window and not is_typing(obj)
    if event.key() == Qt.Key.Key_Space and mine:
        if not event.isAutoRepeat():
            with window.errors.reporting():
                window.controller.set_neutral(kind == QEvent.Type.KeyPress)
        return True
    if kind != QEvent.Type.KeyPress:
        return False
    if event.key() == Qt.Key.Key_Escape and obj is window.comment:
        window.face.setFocus()
        return True
    if event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter) \
            and not event.modifiers() & ~Qt.KeyboardModifier.KeypadModifier \
            and window._in_grid() and mine and window.controller.current_target is not None:
        with window.errors.reporting():
            window._enlarge(window.controller.current_target)
        return True
    return False
