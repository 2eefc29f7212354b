"""Every stored candidate and its samples with their status, filterable, one click to go there.

Display only: rows come from the controller's items and statuses; a click asks the controller to
move, and the list follows the controller's position with its signals blocked.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QBrush, QColor
from PySide6.QtWidgets import (QAbstractItemView, QComboBox, QHBoxLayout, QLabel, QTreeWidget,
                               QTreeWidgetItem, QVBoxLayout, QWidget)

from ..model.blinding import HIDDEN, HIDDEN_TEXT
from ..model.controller import FILTERS, ReviewController
from ..model.ports import Target

COLOURS = {"approved": "#2b8a3e", "rejected": "#c92a2a", "pending": "#868e96", "hidden": "#adb5bd"}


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
        self.tree = QTreeWidget()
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

    def refresh(self) -> None:
        """Rebuild from the controller (after a generation, a verdict, a filter change)."""
        c = self.controller
        name = self.filter.currentText()
        self.tree.setUpdatesEnabled(False)
        self.tree.clear()
        self._items = {}
        shown = 0
        for cand in c.items:
            own = c.status((cand.id, None))
            top = QTreeWidgetItem([cand.label, own.mine or "", self._cand_status(cand.id)])
            top.setData(0, Qt.ItemDataRole.UserRole, (cand.id, None))
            self._paint(top, self._cand_status(cand.id))
            kids = 0
            for s in cand.samples:
                t = (cand.id, s.id)
                st = c.status(t)
                if not c.visible(t, name):
                    continue
                kid = QTreeWidgetItem([f"sample {s.index + 1} (seed {s.seed})", st.mine or "",
                                       st.status])
                kid.setData(0, Qt.ItemDataRole.UserRole, t)
                self._paint(kid, st.status)
                top.addChild(kid)
                self._items[t] = kid
                kids += 1
            if kids or (not cand.samples and c.visible((cand.id, None), name)):
                self.tree.addTopLevelItem(top)
                top.setExpanded(True)
                if not cand.samples:
                    self._items[(cand.id, None)] = top
                shown += kids or 1
        self.count.setText(f"{shown} shown")
        self.tree.setUpdatesEnabled(True)
        self.follow()

    def _cand_status(self, cid: Any) -> str:
        """A candidate's status as the store gives it for the candidate target."""
        return self.controller.status((cid, None)).status

    @staticmethod
    def _paint(item: QTreeWidgetItem, status: str) -> None:
        item.setForeground(2, QBrush(QColor(COLOURS.get(status, "#000000"))))
        if status == HIDDEN:
            item.setToolTip(2, f"{HIDDEN_TEXT} (View > Lead view shows every status)")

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
        target = item.data(0, Qt.ItemDataRole.UserRole)
        if target is not None:
            if target[1] is None and item.childCount():
                target = item.child(0).data(0, Qt.ItemDataRole.UserRole)
            self.targetChosen.emit(target)
