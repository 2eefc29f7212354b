"""The export dialog over the store's export: where to, static or animated, which approval policy,
and a summary of what will be written (asked of the store, never computed here)."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (QComboBox, QDialog, QDialogButtonBox, QFileDialog, QFormLayout,
                               QHBoxLayout, QLabel, QLineEdit, QPushButton, QRadioButton,
                               QVBoxLayout, QWidget)

from ...core.players import PLAYERS, TARGETS
from ..model.ports import StorePort
from .errors import ErrorChannel

POLICIES = ("majority", "unanimous", "at-least-2")


class ExportDialog(QDialog):
    def __init__(self, store: StorePort, default_dir: Path, report: ErrorChannel,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Export approved profiles")
        self.setObjectName("exportDialog")
        self.store = store
        self.report = report
        self.folder = QLineEdit(str(default_dir))
        self.folder.setObjectName("exportFolder")
        browse = QPushButton("Browse...")
        browse.clicked.connect(self._browse)
        self.static = QRadioButton("static (one frame per sample)")
        self.animated = QRadioButton("animated (onset, apex, offset)")
        self.static.setChecked(True)
        self.policy = QComboBox()
        self.policy.setEditable(True)
        self.policy.addItems(list(POLICIES))
        self.player = QComboBox()
        self.player.setObjectName("exportPlayer")
        self.player.addItems(list(PLAYERS))
        for i, name in enumerate(PLAYERS):
            self.player.setItemData(i, TARGETS[name], Qt.ItemDataRole.ToolTipRole)
        self.player.setToolTip("\n".join(f"{n}: {t}" for n, t in TARGETS.items()))
        self.summary = QLabel("")
        self.summary.setObjectName("exportSummary")
        self.summary.setWordWrap(True)
        self.outcome = QLabel("")  # not self.result: QDialog.result() is Qt's
        self.outcome.setObjectName("exportResult")
        self.outcome.setWordWrap(True)
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        self.export_button = self.buttons.addButton("Export",
                                                    QDialogButtonBox.ButtonRole.ActionRole)
        self.export_button.setObjectName("exportButton")
        self.export_button.clicked.connect(self.do_export)
        self.buttons.rejected.connect(self.reject)
        for w in (self.static, self.animated):
            w.toggled.connect(self.update_summary)
        self.policy.currentTextChanged.connect(self.update_summary)
        self.player.currentTextChanged.connect(self.update_summary)
        row = QHBoxLayout()
        row.addWidget(self.folder, 1)
        row.addWidget(browse)
        form = QFormLayout()
        form.addRow("Folder", row)
        kind = QVBoxLayout()
        kind.addWidget(self.static)
        kind.addWidget(self.animated)
        form.addRow("Files", kind)
        form.addRow("For the player", self.player)
        form.addRow("Approved when", self.policy)
        layout = QVBoxLayout(self)
        layout.addLayout(form)
        layout.addWidget(QLabel("<b>What will be written</b>"))
        layout.addWidget(self.summary)
        layout.addWidget(self.outcome)
        layout.addWidget(self.buttons)
        self.resize(560, 300)
        self.update_summary()

    def _browse(self) -> None:
        folder = QFileDialog.getExistingDirectory(self, "Export into", self.folder.text())
        if folder:
            self.folder.setText(folder)

    def update_summary(self) -> None:
        with self.report.reporting("Export"):
            s = self.store.export_preview(self.policy.currentText(), self.animated.isChecked(),
                                          self.player.currentText())
            self.summary.setText(s.text + ("\n" + ", ".join(s.files[:6])
                                           + (" ..." if len(s.files) > 6 else "")
                                           if s.files else ""))
            self.export_button.setEnabled(bool(s.files))

    def do_export(self) -> None:
        """Export now; a failure is reported through the error channel and nothing is left half
        written (the store guarantees it)."""
        with self.report.reporting("Export failed"):
            out = self.store.export(Path(self.folder.text()).expanduser(),
                                    self.policy.currentText(), self.animated.isChecked(),
                                    self.player.currentText())
            self.outcome.setText(out.text)
