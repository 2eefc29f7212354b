"""Every stored candidate and its samples with their status, filterable, one click to go there.

Display only: rows come from the controller's items and statuses; a click asks the controller to
move, and the list follows the controller's position with its signals blocked. The status
column's tooltip is the policy's reading (why it is approved), asked of the controller when the
tooltip is wanted: one read of one candidate, not one per row at every refresh.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import QEvent, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QHelpEvent
from PySide6.QtWidgets import (QAbstractItemView, QComboBox, QHBoxLayout, QLabel, QToolTip,
                               QTreeWidget, QTreeWidgetItem, QVBoxLayout, QWidget)

from ...core.review_terms import Target
from ..model.controller import FILTERS, ReviewController

COLOURS = {"approved": "#2b8a3e", "rejected": "#c92a2a", "pending": "#868e96", "hidden": "#adb5bd"}
STATUS_COLUMN = 2


class ReasonTree(QTreeWidget):
    """The list's tree: over the status column, the tooltip says why (``reason(target)``)."""

    def __init__(self, reason, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.reason = reason

    def viewportEvent(self, event: QEvent) -> bool:
        if event.type() == QEvent.Type.ToolTip and isinstance(event, QHelpEvent):
            item = self.itemAt(event.pos())
            target = None if item is None else item.data(0, Qt.ItemDataRole.UserRole)
            if target is not None and self.columnAt(event.pos().x()) == STATUS_COLUMN:
                QToolTip.showText(event.globalPos(), self.reason(target), self.viewport())
                return True
        return super().viewportEvent(event)


class CandidateList(QWidget):
    targetChosen = Signal(object)  # a Target

    def __init__(self, controller: ReviewController, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.controller = controller
        self.filter = QComboBox()
        self.filter.setObjectName("statusFilter")
        self.filter.addItems(list(FILTERS))
        self.filter.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.filter.currentTextChanged.connect(lambda _t: self.refresh())
        self.tree = ReasonTree(controller.wording.status_reason)
        self.tree.setObjectName("candidateList")
        self.tree.setHeaderLabels(["candidate / sample", "yours", "status"])
        self.tree.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.tree.setFocusPolicy(Qt.FocusPolicy.NoFocus)  # arrows move the review, not the list
        self.tree.itemClicked.connect(self._clicked)
        self.tree.setColumnWidth(0, 170)
        self.tree.setColumnWidth(1, 55)
        self.count = QLabel("")
        top = QHBoxLayout()
        top.addWidget(QLabel("Show"))
        top.addWidget(self.filter, 1)
        top.addWidget(self.count)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addLayout(top)
        layout.addWidget(self.tree)
        self._items: dict[Target, QTreeWidgetItem] = {}
        self._tops: dict[Any, QTreeWidgetItem] = {}  # candidate id -> its row, when listed

    def refresh(self) -> None:
        """Rebuild from the controller (after a generation, a verdict, a filter change)."""
        c = self.controller
        name = self.filter.currentText()
        self.tree.setUpdatesEnabled(False)
        self.tree.invisibleRootItem().takeChildren()  # clear() takes seconds on 50,000 rows
        self._items = {}
        self._tops = {}
        keep = FILTERS[name]
        shown = 0
        for cand in c.items:
            whole = Target(cand.id)
            own = c.status(whole)
            top = QTreeWidgetItem([cand.label, own.mine or "", own.status])
            top.setData(0, Qt.ItemDataRole.UserRole, whole)
            self._paint(top, own.status)
            kids = 0
            for s in cand.samples:
                t = Target(cand.id, s.index)
                st = c.status(t)
                if not keep(st):
                    continue
                kid = QTreeWidgetItem([f"sample {s.index + 1} (seed {s.seed})", st.mine or "",
                                       st.status])
                kid.setData(0, Qt.ItemDataRole.UserRole, t)
                self._paint(kid, st.status)
                top.addChild(kid)
                self._items[t] = kid
                kids += 1
            if kids or (not cand.samples and keep(own)):
                self.tree.addTopLevelItem(top)
                self._tops[cand.id] = top
                top.setExpanded(True)
                if not cand.samples:
                    self._items[whole] = top
                shown += kids or 1
        self.count.setText(f"{shown} shown")
        self.tree.setUpdatesEnabled(True)
        self.follow()

    def refresh_targets(self, targets: set[Target]) -> None:
        """Show the new status of these targets (and of their candidates) in their rows only,
        as long as the filter still shows just the same rows; otherwise rebuild."""
        c = self.controller
        name = self.filter.currentText()
        for t in targets:
            entry = c.catalog.by_id.get(t.candidate_id)
            is_row = entry is not None and (t.sample_index is not None or not entry.samples)
            if entry is None or is_row and (t in self._items) != c.visible(t, name):
                self.refresh()  # a row appears or goes: the filter's rows change
                return
        for target in targets:
            st = c.status(target)
            item = (self._items.get(target) if target.sample_index is not None
                    else self._tops.get(target.candidate_id))
            if item is not None:
                item.setText(1, st.mine or "")
                item.setText(2, st.status)
                self._paint(item, st.status)
        self.follow()

    @staticmethod
    def _paint(item: QTreeWidgetItem, status: str) -> None:
        item.setForeground(2, QBrush(QColor(COLOURS.get(status, "#000000"))))

    def follow(self) -> None:
        """Select the controller's current target (signals blocked: display only)."""
        target = self.controller.current_target
        item = self._items.get(target) if target is not None else None
        self.tree.blockSignals(True)
        self.tree.clearSelection()
        if item is not None:
            item.setSelected(True)
            self.tree.scrollToItem(item)
        self.tree.blockSignals(False)

    def _clicked(self, item: QTreeWidgetItem, _column: int) -> None:
        data = item.data(0, Qt.ItemDataRole.UserRole)
        if data is not None:
            first = item.child(0)
            if data[1] is None and first is not None:
                data = first.data(0, Qt.ItemDataRole.UserRole)
            self.targetChosen.emit(Target(*data))  # as set (Qt may hand back a plain tuple)
