"""The export dialog over the store's export: where to, static or animated, which approval policy,
which engines' formats besides (glTF, ARKit, FACS, when the window has the engine port), and a
summary of what will be written (asked of the store or the engine port, never computed here).
The store exports what the window's reviewer may see (the lead view: everything), and the dialog
says which (``scope``)."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (QCheckBox, QComboBox, QDialog, QDialogButtonBox, QFileDialog,
                               QFormLayout, QHBoxLayout, QLabel, QLineEdit, QPushButton,
                               QRadioButton, QVBoxLayout, QWidget)

from ...core.players import PLAYERS, TARGETS
from ..model.ports import EnginePort, ExportSummary, StorePort
from .errors import ErrorChannel

POLICIES = ("majority", "unanimous", "at-least-2")


class ExportDialog(QDialog):
    def __init__(self, store: StorePort, default_dir: Path, report: ErrorChannel,
                 parent: QWidget | None = None, engines: EnginePort | None = None,
                 scope: str = "") -> None:
        super().__init__(parent)
        self.setWindowTitle("Export approved profiles")
        self.setObjectName("exportDialog")
        self.store = store
        self.engines = engines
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
        self.scope = QLabel(scope)  # whose view of the review the export holds
        self.scope.setObjectName("exportScope")
        self.scope.setWordWrap(True)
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
        self.formats: dict[str, QCheckBox] = {}
        self.each_sample = QCheckBox("each approved sample too")
        self.each_sample.setObjectName("exportEachSample")
        layout = QVBoxLayout(self)
        layout.addLayout(self._form(browse))
        layout.addWidget(QLabel("<b>What will be written</b>"))
        layout.addWidget(self.scope)
        layout.addWidget(self.summary)
        layout.addWidget(self.outcome)
        layout.addWidget(self.buttons)
        self.resize(560, 300)
        self.update_summary()

    def _form(self, browse: QPushButton) -> QFormLayout:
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
        if self.engines is not None:
            form.addRow("Also for engines", self._engine_boxes(self.engines))
        return form

    def _engine_boxes(self, engines: EnginePort) -> QVBoxLayout:
        """A check box per engine format (glTF, ARKit, FACS) and one for each sample."""
        column = QVBoxLayout()
        for name, what in engines.formats.items():
            box = QCheckBox(f"{name}: {what}")
            box.setObjectName(f"exportFormat_{name}")
            box.toggled.connect(self.update_summary)
            self.formats[name] = box
            column.addWidget(box)
        self.each_sample.toggled.connect(self.update_summary)
        column.addWidget(self.each_sample)
        return column

    def chosen_formats(self) -> tuple[str, ...]:
        return tuple(name for name, box in self.formats.items() if box.isChecked())

    def _browse(self) -> None:
        folder = QFileDialog.getExistingDirectory(self, "Export into", self.folder.text())
        if folder:
            self.folder.setText(folder)

    def update_summary(self) -> None:
        with self.report.reporting("Export"):
            s = self._call("export_preview")
            self.summary.setText(s.text + ("\n" + ", ".join(s.files[:6])
                                           + (" ..." if len(s.files) > 6 else "")
                                           if s.files else ""))
            self.export_button.setEnabled(bool(s.files))

    def do_export(self) -> None:
        """Export now; a failure is reported through the error channel and nothing is left half
        written (the store guarantees it)."""
        with self.report.reporting("Export failed"):
            out = self._call("export", Path(self.folder.text()).expanduser())
            self.outcome.setText(out.text)

    def _call(self, method: str, *where: Path) -> ExportSummary:
        """The store's export, or the engine port's when an engine format is chosen."""
        options = (self.policy.currentText(), self.animated.isChecked(), self.player.currentText())
        formats = self.chosen_formats()
        if formats and self.engines is not None:
            return getattr(self.engines, method)(*where, *options, formats, self.each_sample.isChecked())
        return getattr(self.store, method)(*where, *options)
