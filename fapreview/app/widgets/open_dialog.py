"""File > Open database...: a review file (browse for one, or type a new name to create it) or a
PostgreSQL server's URL, in one field."""

from __future__ import annotations

from PySide6.QtWidgets import (QDialog, QDialogButtonBox, QFileDialog, QHBoxLayout, QLabel,
                               QLineEdit, QPushButton, QVBoxLayout, QWidget)

HINT = ("A review file (a new name creates one), or a server:\n"
        "postgresql://USER@HOST:PORT/DATABASE (the password goes in ~/.pgpass, never here)")


class OpenDialog(QDialog):
    def __init__(self, current: str = "", parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Open a review database")
        self.setObjectName("openDialog")
        self.target = QLineEdit(current)
        self.target.setObjectName("openTarget")
        self.target.setPlaceholderText("db/fapreview.sqlite3 or postgresql://anna@host:5432/panel")
        browse = QPushButton("Browse...")
        browse.clicked.connect(self._browse)
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Open
                                        | QDialogButtonBox.StandardButton.Cancel)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        self.target.textChanged.connect(self._enable)
        row = QHBoxLayout()
        row.addWidget(self.target, 1)
        row.addWidget(browse)
        layout = QVBoxLayout(self)
        layout.addWidget(QLabel(HINT))
        layout.addLayout(row)
        layout.addWidget(self.buttons)
        self.resize(560, 140)
        self._enable(self.target.text())

    def _browse(self) -> None:
        path, _ = QFileDialog.getSaveFileName(
            self, "Open or create a review database", self.target.text(),
            "SQLite (*.sqlite3 *.db);;All (*)", options=QFileDialog.Option.DontConfirmOverwrite)
        if path:
            self.target.setText(path)

    def _enable(self, text: str) -> None:
        self.buttons.button(QDialogButtonBox.StandardButton.Open).setEnabled(bool(text.strip()))

    def chosen(self) -> str:
        return self.target.text().strip()
