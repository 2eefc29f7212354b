"""The FAP table beside the render: each FAP's range, the value asked beside the value the head
draws (rows drawn other than asked marked, the face's reason in their tooltip), and the rule that
made it.

Experts judge a candidate better when they can see why a brow is up; the tooltip of each row holds
the whole trace (inputs, r, w, raw range, notes). Display only: the rows, and which FAPs the head
cannot show, come from :mod:`fapreview.app.model.fap_rows`.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QBrush, QColor, QResizeEvent
from PySide6.QtWidgets import QAbstractItemView, QHeaderView, QTableWidget, QTableWidgetItem, QWidget

from ..model.fap_rows import FapRow

COLUMNS = ("FAP", "name", "range", "asked", "drawn", "rule")
ASKED, DRAWN = 3, 4
#: A row the head draws other than asked.
REDUCED = QColor("#fff3bf")


class FapTable(QTableWidget):
    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(0, len(COLUMNS), parent)
        self.setObjectName("fapTable")
        self.setHorizontalHeaderLabels(list(COLUMNS))
        self.verticalHeader().setVisible(False)
        self.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.setFocusPolicy(Qt.FocusPolicy.NoFocus)  # keys stay with the review
        self.setAlternatingRowColors(True)
        self.setMinimumWidth(400)  # six columns: the range, asked and drawn, and some of the rule
        # Fit the pane's width (no sideways scrolling at 1280 px): the numbers and names take what
        # they need, the rule takes the rest and wraps within its row.
        # Columns are fitted on a rebuild only (a mode that fits them on every cell written would
        # measure the whole column at each of the review's "next").
        header = self.horizontalHeader()
        header.setSectionResizeMode(QHeaderView.ResizeMode.Interactive)
        header.setSectionResizeMode(len(COLUMNS) - 1, QHeaderView.ResizeMode.Stretch)
        self.setWordWrap(True)  # rows are fitted to their rule on a rebuild and a resize only:
        # fitting them on every value written costs a millisecond a cell, on every "next"
        self._shown: tuple[tuple[int, int, int, str, str], ...] = ()
        self.rows_shown: list[FapRow] = []

    def resizeEvent(self, event: QResizeEvent) -> None:
        super().resizeEvent(event)
        self.resizeRowsToContents()  # the rule column's width changed: its wrapping too
    def _cell(self, row: int, column: int) -> QTableWidgetItem:
        """A cell that set_rows filled (every cell of the rows shown has an item)."""
        item = self.item(row, column)
        assert item is not None
        return item

    def set_rows(self, rows: list[FapRow]) -> None:
        """Show ``rows``; FAPs the head cannot show are marked, never hidden. Moving between
        samples of one candidate changes only the values, so only that column is rewritten (the
        review's "next" stays fast)."""
        self.rows_shown = list(rows)
        shape = tuple((r.fap, r.lo, r.hi, r.rule, r.not_shown) for r in rows)
        if shape == self._shown:
            for i, row in enumerate(rows):
                self._values(i, row)
                tip = self._tip(row)
                if self._cell(i, 0).toolTip() != tip:  # the sample's review status changed
                    for j in range(len(COLUMNS)):
                        self._cell(i, j).setToolTip(tip)
            return
        self.setUpdatesEnabled(False)
        self.setRowCount(len(rows))
        for i, row in enumerate(rows):
            why = row.not_shown
            rule = row.rule + (" — not shown by this head" if why else "")
            cells = (str(row.fap), row.name, f"[{row.lo}, {row.hi}]", "", "", rule)
            for j, text in enumerate(cells):
                item = QTableWidgetItem(text)
                item.setToolTip(self._tip(row))
                if why:
                    item.setForeground(QBrush(QColor("#c92a2a")))
                if j in (0, ASKED, DRAWN):
                    item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
                self.setItem(i, j, item)
            self._values(i, row)
        for col in range(len(COLUMNS) - 1):
            self.resizeColumnToContents(col)
        self.resizeRowsToContents()
        self.setUpdatesEnabled(True)
        self._shown = shape

    def _values(self, i: int, row: FapRow) -> None:
        """The asked and drawn cells of row ``i``; a row drawn other than asked is marked (a
        sign and a colour), with the face's reason in its tooltip."""
        self._cell(i, ASKED).setText("" if row.asked is None else str(row.asked))
        drawn = self._cell(i, DRAWN)
        drawn.setText("" if row.drawn is None else
                      f"{row.drawn} \u26a0" if row.reduced else str(row.drawn))
        colour = QBrush(REDUCED) if row.reduced else QBrush()
        for j in range(len(COLUMNS)):
            self._cell(i, j).setBackground(colour)
        drawn.setToolTip(self._tip(row))

    @staticmethod
    def _drawn_tip(row: FapRow) -> str:
        return (f"Asked {row.asked}, drawn {row.drawn} ({row.change})"
                + (f": {row.why}" if row.why else ""))

    def _tip(self, row: FapRow) -> str:
        drawn = f"\n{self._drawn_tip(row)}" if row.reduced else ""
        return row.detail + drawn + (f"\nThis head cannot show it: {row.not_shown}"
                                     if row.not_shown else "")
