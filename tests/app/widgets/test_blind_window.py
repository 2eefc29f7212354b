"""No peeking in the real window: a colleague's verdict shows neither in the candidate list, the
header, the compare grid nor the FAP table's tooltips until the reviewer has judged the sample;
View > Lead view (Ann stored the review's first request: she leads it) shows it once she says
yes to its question."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QMessageBox

from fapreview.core.generate import Options, Request


def _list_status(window, target) -> str:
    return window.list._items[target].text(2)


def test_the_window_hides_what_the_reviewer_has_not_judged(qtbot, make_window, store):
    window = make_window(store, None, reviewer="ann")
    c = window.controller
    c.generate(Request("depressed", options=Options(samples=2)))
    first = c.targets[0]
    store.store.record_verdict("bob", first, "approve")
    window.reload()
    assert _list_status(window, first) == "hidden"
    assert window.list.tree.reason(first) == "status: hidden until you judge it"  # its tooltip
    assert "status: hidden until you judge it" in window.header.text()
    assert window.table.item(0, 0).toolTip().endswith("Review status: hidden until you judge it")
    window.toggle_compare()
    assert window.grid.cells[0].face.toolTip().endswith("Review status: hidden until you judge it")
    window.toggle_compare()
    window.list.filter.setCurrentText("approved")
    assert first not in window.list._items  # a filter by status shows nothing it would hide
    window.list.filter.setCurrentText("all")

    lead = window.findChild(QAction, "action_toggle_lead_view")
    assert lead.isCheckable() and not lead.isChecked()
    lead.trigger()  # View > Lead view
    window.panel.question.button(QMessageBox.StandardButton.Yes).click()
    assert lead.isChecked() and _list_status(window, first) == "approved"
    assert "approved: approved by bob" in window.header.text()
    assert window.list.tree.reason(first) == "approved: approved by bob (majority)"
    assert window.table.item(0, 0).toolTip().endswith("Review status: approved")
    lead.trigger()
    assert _list_status(window, first) == "hidden"

    qtbot.keyClick(window.face, Qt.Key.Key_R)  # Ann's own verdict on the first sample...
    assert _list_status(window, first) == "rejected"  # ...reveals it: one approve, one reject
    assert window.list._items[first].text(1) == "reject"
    assert _list_status(window, c.targets[1]) == "hidden"  # even "nobody decided" says something
