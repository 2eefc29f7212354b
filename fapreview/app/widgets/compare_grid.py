"""Compare: every Gaussian sample of one candidate side by side, each with its own verdict.

The grid size is configurable (3x3 by default) and pages when a candidate has more samples than
cells. The current sample has a border (the keyboard's verdicts apply to it, as in the review);
it stays there after a verdict, unless "Move on after a verdict" is set; clicking a face enlarges
it in the review tab. Display only: which samples are on the page, their
captions and render keys come from :class:`~fapreview.app.model.compare.ComparePages`.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QColor, QImage
from PySide6.QtWidgets import (QCheckBox, QGridLayout, QHBoxLayout, QLabel, QPushButton,
                               QSizePolicy, QSpinBox, QVBoxLayout, QWidget)

from ...core.review_terms import Target
from ..model.blinding import status_text
from ..model.compare import CompareCell, ComparePages
from ..model.ports import RenderKey
from .face_view import FaceView

STATUS_COLOURS = {"approve": QColor("#2b8a3e"), "reject": QColor("#c92a2a"),
                  "skip": QColor("#f08c00")}


class Cell(QWidget):
    verdict = Signal(object, str)  # (target, verdict)
    enlarge = Signal(object)
    difference = Signal(object)  # the target whose difference map is toggled

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.target: Target | None = None
        self.face = FaceView(minimum=80)
        self.face.setToolTip("Click to enlarge")
        self.face.clicked.connect(lambda: self.target and self.enlarge.emit(self.target))
        self.caption = QLabel("")
        self.caption.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.caption.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        buttons = QHBoxLayout()
        self.buttons: dict[str, QPushButton] = {}
        for verdict, text in (("approve", "Approve"), ("reject", "Reject"), ("skip", "Skip")):
            b = QPushButton(text)
            b.setToolTip(f"{text} this sample")
            b.setMinimumWidth(30)  # a cell may be narrow: the grid must fit a 1280-pixel screen
            b.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)
            b.setObjectName(f"cell_{verdict}")
            b.clicked.connect(lambda _c=False, v=verdict: self.target and
                              self.verdict.emit(self.target, v))
            buttons.addWidget(b)
            self.buttons[verdict] = b
        self.diff = QPushButton("Diff")
        self.diff.setObjectName("cell_difference")
        self.diff.setCheckable(True)
        self.diff.setToolTip("Heat map of this sample's difference from the centres of its "
                             "candidate's ranges")
        self.diff.setMinimumWidth(30)
        self.diff.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
        self.diff.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.diff.clicked.connect(lambda _c=False: self.target and self.difference.emit(self.target))
        buttons.addWidget(self.diff)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.addWidget(self.face, 1)
        layout.addWidget(self.caption)
        layout.addLayout(buttons)

    def show_cell(self, cell: CompareCell | None) -> None:
        """Show one face of the page, or hide this cell (None: the page has fewer faces)."""
        self.target = None if cell is None else cell.target
        self.setVisible(cell is not None)
        self.caption.setText("" if cell is None else cell.caption)
        self.face.want(None if cell is None else cell.key)
        self.face.setToolTip("Click to enlarge" if cell is None else
                             f"Click to enlarge\nReview status: {status_text(cell.status)}")
        mine = None if cell is None else cell.mine
        colour = STATUS_COLOURS.get(mine or "")
        self.face.set_border(QColor("#4dabf7") if cell is not None and cell.current else colour)
        for v, b in self.buttons.items():
            b.setStyleSheet("font-weight: bold" if v == mine else "")
        self.diff.blockSignals(True)
        self.diff.setChecked(cell is not None and cell.difference)
        self.diff.setEnabled(cell is not None and cell.target[1] is not None)
        self.diff.blockSignals(False)


class CompareGrid(QWidget):
    verdictGiven = Signal(object, str)
    enlarge = Signal(object)
    keysChanged = Signal()  # the window should ask the render queue again

    def __init__(self, pages: ComparePages, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.pages = pages
        self.rows = QSpinBox()
        self.cols = QSpinBox()
        for box, value, name in ((self.rows, pages.rows, "gridRows"),
                                 (self.cols, pages.cols, "gridCols")):
            box.setRange(1, 8)
            box.setValue(value)
            box.setObjectName(name)
            box.setFocusPolicy(Qt.FocusPolicy.ClickFocus)  # the grid's keys stay with the grid
            box.valueChanged.connect(self._reshape)
        self.prev_page = QPushButton("< Page")
        self.next_page = QPushButton("Page >")
        for b in (self.prev_page, self.next_page):
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.prev_page.clicked.connect(lambda: self._turn(-1))
        self.next_page.clicked.connect(lambda: self._turn(1))
        self.advance = QCheckBox("Move on after a verdict")
        self.advance.setObjectName("gridAdvance")
        self.advance.setToolTip("After A, R or S the selection moves to the next face (off: it "
                                "stays on the face just judged)")
        self.advance.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.advance.setChecked(pages.advance)
        self.advance.toggled.connect(lambda on: setattr(self.pages, "advance", bool(on)))
        self.title = QLabel("")  # a row of its own: beside the controls it was cut ("0 app")
        self.title.setObjectName("compareTitle")
        self.title.setWordWrap(True)
        self.title.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        top = QHBoxLayout()
        top.addWidget(QLabel("Grid"))
        top.addWidget(self.rows)
        top.addWidget(QLabel("x"))
        top.addWidget(self.cols)
        top.addWidget(self.prev_page)
        top.addWidget(self.next_page)
        top.addWidget(self.advance)
        self.grid = QGridLayout()
        self.grid.setSpacing(4)
        layout = QVBoxLayout(self)
        top.insertWidget(0, self.title, 1)
        layout.addLayout(top)
        layout.addLayout(self.grid, 1)
        self.cells: list[Cell] = []
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)  # arrows, A/R/S and Return (the window)
        self._build()

    def _build(self) -> None:
        for cell in self.cells:
            self.grid.removeWidget(cell)
            cell.deleteLater()
        self.cells = []
        for i in range(self.pages.cell_count):
            cell = Cell(self)
            cell.verdict.connect(self.verdictGiven)
            cell.enlarge.connect(self.enlarge)
            cell.difference.connect(self._toggle_difference)
            self.grid.addWidget(cell, i // self.pages.cols, i % self.pages.cols)
            self.cells.append(cell)

    def _reshape(self) -> None:
        self.pages.set_shape(self.rows.value(), self.cols.value())
        self._build()
        self.refresh(follow=False)  # set_shape has turned to the current sample's page
        self.keysChanged.emit()

    def _toggle_difference(self, target: object) -> None:
        self.pages.toggle_difference(target)  # type: ignore[arg-type]
        self.refresh(follow=False)
        self.keysChanged.emit()

    def _turn(self, delta: int) -> None:
        if self.pages.turn(delta):
            self.refresh(follow=False)
            self.keysChanged.emit()

    def keys(self) -> list[RenderKey]:
        return self.pages.keys()

    def refresh(self, follow: bool = True) -> None:
        """Show the current candidate; with ``follow`` the page turns to the current sample."""
        if follow:
            self.pages.follow()
        self.title.setText(self.pages.title())
        shown = self.pages.cells()
        for i, cell in enumerate(self.cells):
            cell.show_cell(shown[i] if i < len(shown) else None)

    def offer(self, key: RenderKey, image: QImage) -> None:
        for cell in self.cells:
            cell.face.offer(key, image)
