"""One FAP in the correction editor: its range on a labelled range slider (superqt's
``QLabeledRangeSlider``, with numeric fields), the value of the sample on screen, and Drop.

Display only: the row shows an :class:`~fapreview.app.model.editor.EditRow` with its signals
blocked, and says what the expert did through its own signals; the editor model checks it.
superqt is imported when the first row is made (the Correct tab), not with the window: importing
it costs a third of a second of the start-up's path to the first render.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QHBoxLayout, QLabel, QPushButton, QSizePolicy, QSpinBox, QWidget

from ..model.editor import EditRow

MARKS = {"added": "#1971c2", "changed": "#e67700"}


class FapEditRow(QWidget):
    rangeEdited = Signal(int, int, int)  # (FAP, lo, hi)
    valueEdited = Signal(int, int)  # (FAP, value)
    dropRequested = Signal(int)
    dragging = Signal(bool)  # a slider handle is held (True) or let go (False)

    def __init__(self, fap: int, parent: QWidget | None = None) -> None:
        from superqt import QLabeledRangeSlider  # here, not at import: see the module's docstring

        super().__init__(parent)
        self.fap = fap
        self.setObjectName(f"fapRow{fap}")
        self.label = QLabel("")
        self.label.setFixedWidth(150)
        self.slider = QLabeledRangeSlider(Qt.Orientation.Horizontal)
        self.slider.setObjectName(f"range{fap}")
        # the handles' own fields hold lo and hi; the slider's ends need no labels of their own
        self.slider.setEdgeLabelMode(QLabeledRangeSlider.EdgeLabelMode.NoLabel)
        self.slider.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
        self.value = QSpinBox()
        self.value.setObjectName(f"value{fap}")
        self.value.setToolTip("The value of the sample on screen")
        self.value.setPrefix("value ")
        self.drop = QPushButton("Drop")
        self.drop.setObjectName(f"drop{fap}")
        self.drop.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.slider.valueChanged.connect(self._range_moved)
        self.slider.sliderPressed.connect(lambda: self.dragging.emit(True))
        self.slider.sliderReleased.connect(lambda: self.dragging.emit(False))
        self.value.valueChanged.connect(lambda v: self.valueEdited.emit(self.fap, int(v)))
        self.drop.clicked.connect(lambda: self.dropRequested.emit(self.fap))
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.label)
        layout.addWidget(self.slider, 1)
        layout.addWidget(self.value)
        layout.addWidget(self.drop)

    def _range_moved(self, pair: tuple[int, ...]) -> None:
        lo, *_, hi = pair
        self.rangeEdited.emit(self.fap, int(lo), int(hi))

    def show_row(self, row: EditRow, edits_values: bool) -> None:
        """Show the model's row (signals blocked: display only)."""
        mark = row.state + (" · not shown by this head" if row.not_shown else "")
        colour = "#c92a2a" if row.not_shown else MARKS.get(row.state, "")
        self.label.setText(f"{row.fap} {row.name}" + (f"  ({mark})" if mark else ""))
        self.label.setStyleSheet(f"color: {colour}" if colour else "")
        before = "new" if row.before is None else f"was [{row.before[0]}, {row.before[1]}]"
        tip = (f"FAP {row.fap} ({row.name}){', unidirectional (0 and up)' if row.unidirectional else ''}"
               f"; {before}" + (f"\nThis head cannot show it: {row.not_shown}" if row.not_shown else ""))
        self.label.setToolTip(tip)
        for w in (self.slider, self.value):
            w.blockSignals(True)
        self.slider.setRange(*row.reach)
        self.slider.setValue((row.lo, row.hi))
        self.value.setRange(*row.reach)
        self.value.setValue(row.value)
        self.value.setEnabled(edits_values)
        for w in (self.slider, self.value):
            w.blockSignals(False)
