"""Pick or create the reviewer every verdict is recorded under (asked on start)."""

from __future__ import annotations

from PySide6.QtWidgets import (QDialog, QDialogButtonBox, QLabel, QLineEdit, QListWidget,
                               QVBoxLayout, QWidget)


class ReviewerDialog(QDialog):
    def __init__(self, names: list[str], db_path: str, current: str | None = None,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Who is reviewing?")
        self.setObjectName("reviewerDialog")
        self.list = QListWidget()
        self.list.setObjectName("reviewerList")
        self.list.addItems(names)
        self.name = QLineEdit(current or "")
        self.name.setObjectName("reviewerName")
        self.name.setPlaceholderText("Your name (a new name creates a reviewer)")
        self.list.currentTextChanged.connect(self.name.setText)
        self.list.itemDoubleClicked.connect(lambda _i: self.accept())
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                        | QDialogButtonBox.StandardButton.Cancel)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        self.name.textChanged.connect(self._enable)
        layout = QVBoxLayout(self)
        layout.addWidget(QLabel(f"Database: {db_path}"))
        if names:
            layout.addWidget(QLabel("Reviewers in this database:"))
            layout.addWidget(self.list)
        else:
            self.list.hide()
        layout.addWidget(QLabel("Every verdict is recorded under this name:"))
        layout.addWidget(self.name)
        layout.addWidget(self.buttons)
        self._enable(self.name.text())
        self.name.setFocus()

    def _enable(self, text: str) -> None:
        ok = self.buttons.button(QDialogButtonBox.StandardButton.Ok)
        ok.setEnabled(bool(text.strip()))

    def chosen(self) -> str:
        return self.name.text().strip()
