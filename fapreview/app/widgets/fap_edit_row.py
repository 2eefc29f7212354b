"""One FAP in the correction editor: its range on a range slider (superqt's ``QRangeSlider``)
with a box for each bound, a box for the value of the sample on screen, and Drop.

Display only: the row shows an :class:`~fapreview.app.model.editor.EditRow` with its signals
blocked, and says what the expert did through its own signals; the editor model checks it.
The boxes are plain text fields, not spin boxes: a number typed beyond the slider's reach or the
range must reach the model and get the core's message, never be clamped silently by the widget;
text that is no whole number is said so (``typedBad``).
superqt is imported when the first row is made (the Correct tab), not with the window: importing
it costs a third of a second of the start-up's path to the first render.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QHBoxLayout, QLabel, QLineEdit, QPushButton, QSizePolicy, QWidget

from ..model.editor import EditRow

MARKS = {"added": "#1971c2", "changed": "#e67700"}
#: The boxes' width in characters ("-1860" and a margin).
BOX_CHARS = 7


class FapEditRow(QWidget):
    rangeEdited = Signal(int, int, int)  # (FAP, lo, hi)
    valueEdited = Signal(int, int)  # (FAP, value)
    typedBad = Signal(int, str, str)  # (FAP, which box, the text typed): not a whole number
    dropRequested = Signal(int)
    dragging = Signal(bool)  # a slider handle is held (True) or let go (False)

    def __init__(self, fap: int, parent: QWidget | None = None) -> None:
        from superqt import QRangeSlider  # here, not at import: see the module's docstring

        super().__init__(parent)
        self.fap = fap
        self.setObjectName(f"fapRow{fap}")
        self.label = QLabel("")
        self.label.setFixedWidth(150)
        self.slider = QRangeSlider(Qt.Orientation.Horizontal)
        self.slider.setObjectName(f"range{fap}")
        self.slider.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
        self.lo_box = self._box(f"lo{fap}", "The range's lower bound (type a number, Enter)")
        self.hi_box = self._box(f"hi{fap}", "The range's upper bound (type a number, Enter)")
        self.value = self._box(f"value{fap}", "The value of the sample on screen (type a number, "
                                              "Enter)")
        self.drop = QPushButton("Drop")
        self.drop.setObjectName(f"drop{fap}")
        self.drop.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.slider.valueChanged.connect(self._range_moved)
        self.slider.sliderPressed.connect(lambda: self.dragging.emit(True))
        self.slider.sliderReleased.connect(lambda: self.dragging.emit(False))
        self.lo_box.editingFinished.connect(self._bounds_typed)
        self.hi_box.editingFinished.connect(self._bounds_typed)
        self.value.editingFinished.connect(self._value_typed)
        self.drop.clicked.connect(lambda: self.dropRequested.emit(self.fap))
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.label)
        layout.addWidget(self.lo_box)
        layout.addWidget(self.slider, 1)
        layout.addWidget(self.hi_box)
        layout.addWidget(QLabel("value"))
        layout.addWidget(self.value)
        layout.addWidget(self.drop)

    def _box(self, name: str, tip: str) -> QLineEdit:
        box = QLineEdit()
        box.setObjectName(name)
        box.setToolTip(tip)
        box.setAlignment(Qt.AlignmentFlag.AlignRight)
        box.setFixedWidth(box.fontMetrics().horizontalAdvance("0") * BOX_CHARS + 12)
        return box

    def _range_moved(self, pair: tuple[int, ...]) -> None:
        lo, *_, hi = pair
        self.rangeEdited.emit(self.fap, int(lo), int(hi))

    def _number(self, box: QLineEdit, which: str) -> int | None:
        text = box.text().strip()
        try:
            return int(text)
        except ValueError:
            self.typedBad.emit(self.fap, which, text)
            return None

    def _bounds_typed(self) -> None:
        lo, hi = self._number(self.lo_box, "lower bound"), self._number(self.hi_box, "upper bound")
        if lo is not None and hi is not None and (lo, hi) != self._shown_range:
            self.rangeEdited.emit(self.fap, lo, hi)

    def _value_typed(self) -> None:
        value = self._number(self.value, "value")
        if value is not None and value != self._shown_value:
            self.valueEdited.emit(self.fap, value)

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
        self._shown_range, self._shown_value = (row.lo, row.hi), row.value
        self.slider.blockSignals(True)
        self.slider.setRange(*row.reach)
        self.slider.setValue((min(row.lo, row.hi), max(row.lo, row.hi)))
        self.slider.blockSignals(False)
        for box, number in ((self.lo_box, row.lo), (self.hi_box, row.hi), (self.value, row.value)):
            if not box.hasFocus() or box.text().strip() == str(number):
                box.setText(str(number))
        self.value.setEnabled(edits_values)
