"""A yes-or-cancel question that waits for its answer without stopping the window (the lead view's
"show everything?", the undo of a verdict given elsewhere): Cancel is the default, and only Yes
acts."""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtWidgets import QAbstractButton, QMessageBox, QWidget

from .errors import ErrorChannel


def ask(host: QWidget, title: str, text: str, name: str, on_yes: Callable[[], None],
        errors: ErrorChannel, then: Callable[[], None] | None = None) -> QMessageBox:
    """Ask ``text``; ``on_yes`` runs (under ``errors``) when the answer is Yes, ``then`` after
    either answer. The open question (object name ``name``), for the window to keep."""
    box = QMessageBox(QMessageBox.Icon.Question, title, text,
                      QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.Cancel, host)
    box.setObjectName(name)
    box.setDefaultButton(QMessageBox.StandardButton.Cancel)

    def answered(button: QAbstractButton) -> None:
        try:
            if box.standardButton(button) == QMessageBox.StandardButton.Yes:
                on_yes()
        finally:
            if then is not None:
                then()
    box.buttonClicked.connect(errors.guard(answered))
    box.open()
    return box
