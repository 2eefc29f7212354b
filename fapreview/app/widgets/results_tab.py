"""The Results tab: a study's statistics and the report's figures (recognition rates, the
confusion matrix, agreement, time per judgement), read from the database when asked. Display
only: the numbers come from the store's study port, the words from
:mod:`fapreview.app.model.results_view`."""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import Qt
from PySide6.QtGui import QPixmap, QResizeEvent
from PySide6.QtWidgets import (QComboBox, QHBoxLayout, QLabel, QPushButton, QScrollArea,
                               QVBoxLayout, QWidget)

from ...core.errors import FapreviewError
from ..model.results_view import study_label, summary_lines
from ..model.study_ports import StudyPort
from .errors import ErrorChannel


class ResultsTab(QWidget):
    def __init__(self, studies: Callable[[], StudyPort | None], errors: ErrorChannel,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.studies = studies
        self.errors = errors
        self.chooser = QComboBox()
        self.chooser.setObjectName("resultsStudy")
        self.chooser.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.chooser.activated.connect(lambda _i: self.errors.guard(self.show_results)())
        self.refresh_button = QPushButton("Refresh")
        self.refresh_button.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.refresh_button.clicked.connect(self.errors.guard(self.refresh))
        self.text = QLabel("No study yet: `fapreview study create` makes one.")
        self.text.setObjectName("resultsText")
        self.text.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.text.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.figures = QVBoxLayout()
        inner = QWidget()
        box = QVBoxLayout(inner)
        box.addWidget(self.text)
        box.addLayout(self.figures)
        box.addStretch(1)
        self.scroll_area = scroll = QScrollArea()  # not self.scroll: QWidget.scroll() is Qt's
        scroll.setWidgetResizable(True)
        scroll.setWidget(inner)
        top = QHBoxLayout()
        top.addWidget(QLabel("Study"))
        top.addWidget(self.chooser, 1)
        top.addWidget(self.refresh_button)
        layout = QVBoxLayout(self)
        layout.addLayout(top)
        layout.addWidget(scroll, 1)
        self.images: list[QLabel] = []
        self._pictures: list[QPixmap] = []  # the figures at full size (the labels show them fitted)

    def refresh(self) -> None:
        """Read the list of studies again and show the chosen one's results."""
        port = self.studies()
        current = self.chooser.currentData()
        self.chooser.clear()
        for item in [] if port is None else port.studies():
            self.chooser.addItem(study_label(item), item.id)
        if current is not None and self.chooser.findData(current) >= 0:
            self.chooser.setCurrentIndex(self.chooser.findData(current))
        self.show_results()

    def clear(self, text: str) -> None:
        """Show ``text`` instead of the results shown before (read as another reader, who may not
        see them)."""
        while self.images:  # the figures of the study shown before
            self.images.pop().deleteLater()
        self._pictures = []
        self.text.setText(text)

    def show_results(self) -> None:
        self.clear("")
        port, study_id = self.studies(), self.chooser.currentData()
        if port is None or study_id is None:
            self.text.setText("No study yet: `fapreview study create` makes one.")
            return
        try:
            results = port.results(int(study_id))
        except FapreviewError as err:  # no answers yet, say: a sentence, not a dialog
            self.text.setText(str(err))
            return
        self.text.setText("\n".join(summary_lines(results)))
        for title, png in results.figures:
            picture = QPixmap()
            picture.loadFromData(png, "PNG")
            label = QLabel()
            label.setObjectName("resultsFigure")
            label.setToolTip(title)
            self.figures.addWidget(label)
            self.images.append(label)
            self._pictures.append(picture)
        self._fit()

    def _fit(self) -> None:
        """Each figure as wide as the tab (never wider than drawn), so a 1000-pixel plot fits."""
        width = max(200, self.scroll_area.viewport().width() - 24)
        for label, picture in zip(self.images, self._pictures, strict=True):
            label.setPixmap(picture if picture.width() <= width else picture.scaledToWidth(
                width, Qt.TransformationMode.SmoothTransformation))

    def resizeEvent(self, event: QResizeEvent) -> None:
        super().resizeEvent(event)
        self._fit()
