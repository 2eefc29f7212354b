"""The FAP table beside the render: each FAP's range, the sampled value, and the rule that made it.

Experts judge a candidate better when they can see why a brow is up; the tooltip of each row holds
the whole trace (inputs, r, w, raw range, notes). Display only: the rows, and which FAPs the head
cannot show, come from :mod:`fapreview.app.model.fap_rows`.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QBrush, QColor, QResizeEvent
from PySide6.QtWidgets import QAbstractItemView, QHeaderView, QTableWidget, QTableWidgetItem, QWidget

from ..model.fap_rows import FapRow

COLUMNS = ("FAP", "name", "range", "value", "rule")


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
        self.setMinimumWidth(340)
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
        shape = tuple((r.fap, r.lo, r.hi, r.rule, r.not_shown) for r in rows)
        if shape == self._shown:
            for i, row in enumerate(rows):
                self._cell(i, 3).setText("" if row.value is None else str(row.value))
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
            cells = (str(row.fap), row.name, f"[{row.lo}, {row.hi}]",
                     "" if row.value is None else str(row.value), rule)
            for j, text in enumerate(cells):
                item = QTableWidgetItem(text)
                item.setToolTip(self._tip(row))
                if why:
                    item.setForeground(QBrush(QColor("#c92a2a")))
                if j in (0, 3):
                    item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
                self.setItem(i, j, item)
        for col in range(len(COLUMNS) - 1):
            self.resizeColumnToContents(col)
        self.resizeRowsToContents()
        self.setUpdatesEnabled(True)
        self._shown = shape

    @staticmethod
    def _tip(row: FapRow) -> str:
        return row.detail + (f"\nThis head cannot show it: {row.not_shown}" if row.not_shown else "")
