"""Compare: every Gaussian sample of one candidate side by side, each with its own verdict.

The grid size is configurable (3x3 by default) and pages when a candidate has more samples than
cells. The current sample has a border (the keyboard's verdicts apply to it, as in the review);
clicking a face enlarges it in the review tab. Display only: cells show what the window gives them.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QColor, QImage
from PySide6.QtWidgets import (QGridLayout, QHBoxLayout, QLabel, QPushButton, QSizePolicy,
                               QSpinBox, QVBoxLayout, QWidget)

from .controller import ReviewController
from .face_view import FaceView
from .ports import RenderKey, Target, Verdict

STATUS_COLOURS = {"approve": QColor("#2b8a3e"), "reject": QColor("#c92a2a"),
                  "skip": QColor("#f08c00")}


class Cell(QWidget):
    verdict = Signal(object, str)  # (target, verdict)
    enlarge = Signal(object)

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
        layout = QVBoxLayout(self)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.addWidget(self.face, 1)
        layout.addWidget(self.caption)
        layout.addLayout(buttons)

    def show_target(self, target: Target | None, caption: str, mine: str | None,
                    current: bool, key: RenderKey | None) -> None:
        self.target = target
        self.setVisible(target is not None)
        self.caption.setText(caption)
        self.face.want(key)
        colour = STATUS_COLOURS.get(mine or "")
        self.face.set_border(QColor("#4dabf7") if current else colour)
        for v, b in self.buttons.items():
            b.setStyleSheet("font-weight: bold" if v == mine else "")


class CompareGrid(QWidget):
    verdictGiven = Signal(object, str)
    enlarge = Signal(object)
    keysChanged = Signal()  # the window should ask the render queue again

    def __init__(self, controller: ReviewController, parent: QWidget | None = None,
                 rows: int = 3, cols: int = 3) -> None:
        super().__init__(parent)
        self.controller = controller
        self.page = 0
        self.rows = QSpinBox()
        self.cols = QSpinBox()
        for box, value, name in ((self.rows, rows, "gridRows"), (self.cols, cols, "gridCols")):
            box.setRange(1, 8)
            box.setValue(value)
            box.setObjectName(name)
            box.valueChanged.connect(self._resize_grid)
        self.prev_page = QPushButton("< Page")
        self.next_page = QPushButton("Page >")
        for b in (self.prev_page, self.next_page):
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.prev_page.clicked.connect(lambda: self._turn(-1))
        self.next_page.clicked.connect(lambda: self._turn(1))
        self.title = QLabel("")
        self.title.setObjectName("compareTitle")
        self.title.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        top = QHBoxLayout()
        top.addWidget(self.title, 1)
        top.addWidget(QLabel("Grid"))
        top.addWidget(self.rows)
        top.addWidget(QLabel("x"))
        top.addWidget(self.cols)
        top.addWidget(self.prev_page)
        top.addWidget(self.next_page)
        self.grid = QGridLayout()
        self.grid.setSpacing(4)
        layout = QVBoxLayout(self)
        layout.addLayout(top)
        layout.addLayout(self.grid, 1)
        self.cells: list[Cell] = []
        self._build()

    @property
    def cell_count(self) -> int:
        return self.rows.value() * self.cols.value()

    @property
    def cell_size(self) -> int:
        """Render size of a cell: big enough for the cell on screen, from a few fixed sizes so the
        cache is shared between grid shapes."""
        longest = max(self.rows.value(), self.cols.value())
        return 384 if longest <= 2 else 256 if longest <= 4 else 128

    def _build(self) -> None:
        for cell in self.cells:
            self.grid.removeWidget(cell)
            cell.deleteLater()
        self.cells = []
        for i in range(self.cell_count):
            cell = Cell(self)
            cell.verdict.connect(self.verdictGiven)
            cell.enlarge.connect(self.enlarge)
            self.grid.addWidget(cell, i // self.cols.value(), i % self.cols.value())
            self.cells.append(cell)

    def _resize_grid(self) -> None:
        self._build()
        self.page = 0
        self.refresh(follow=True)
        self.keysChanged.emit()

    def _turn(self, delta: int) -> None:
        cand = self.controller.current_candidate
        if cand is None:
            return
        pages = max(1, -(-max(len(cand.samples), 1) // self.cell_count))
        self.page = min(max(self.page + delta, 0), pages - 1)
        self.refresh(follow=False)
        self.keysChanged.emit()

    def targets(self) -> list[Target]:
        """The targets of the page on screen."""
        cand = self.controller.current_candidate
        if cand is None:
            return []
        all_targets: list[Target] = ([(cand.id, s.id) for s in cand.samples]
                                     if cand.samples else [(cand.id, None)])
        start = self.page * self.cell_count
        return all_targets[start:start + self.cell_count]

    def keys(self) -> list[RenderKey]:
        c = self.controller
        return [c.key_for(t, size=self.cell_size) for t in self.targets()]

    def refresh(self, follow: bool = True) -> None:
        """Show the current candidate; with ``follow`` the page turns to the current sample."""
        c = self.controller
        cand = c.current_candidate
        current = c.current_target
        if cand is None:
            self.title.setText("Nothing to compare yet")
            for cell in self.cells:
                cell.show_target(None, "", None, False, None)
            return
        if follow and current is not None and cand.samples:
            ids = [s.id for s in cand.samples]
            if current[1] in ids:
                self.page = ids.index(current[1]) // self.cell_count
        targets = self.targets()
        approved = sum(1 for s in cand.samples if c.status((cand.id, s.id)).mine == "approve")
        self.title.setText(f"{cand.label}: {len(cand.samples)} samples, "
                           f"{approved} approved by you")
        by_id: dict[Any, Any] = {s.id: s for s in cand.samples}
        for i, cell in enumerate(self.cells):
            if i < len(targets):
                t = targets[i]
                s = by_id.get(t[1])
                st = c.status(t)
                caption = (f"sample {s.index + 1} · {st.mine or 'not judged'}" if s is not None
                           else f"centre · {st.mine or 'not judged'}")
                cell.show_target(t, caption, st.mine, t == current,
                                 c.key_for(t, size=self.cell_size))
            else:
                cell.show_target(None, "", None, False, None)

    def offer(self, key: RenderKey, image: QImage) -> None:
        for cell in self.cells:
            cell.face.offer(key, image)

    def verdict_for(self, target: Target, verdict: Verdict) -> None:
        self.verdictGiven.emit(target, verdict)
