"""Whose review a window shows, in the real window on a real SQLite file (and the tests' real
PostgreSQL server for the lead view): a comment belongs to the reviewer who typed it, the export
dialog of a reviewer who is no lead holds only what they may see, and the lead view is a lead's
only, asked before it shows and recorded."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QDialogButtonBox, QMessageBox

from fapreview.app.adapters.store import StoreAdapter
from fapreview.core.errors import FapreviewError
from fapreview.core.generate import Options, Request
from fapreview.core.review_terms import Target
from fapreview.review.store import Store


def key(qtbot, window, k, modifier=Qt.KeyboardModifier.NoModifier) -> None:
    qtbot.keyClick(window.face, k, modifier)


def switch_reviewer(qtbot, window, name: str) -> None:
    """File > Change reviewer... (Ctrl+Shift+R), a name typed, OK."""
    key(qtbot, window, Qt.Key.Key_R,
        Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
    dialog = window.dialogs["reviewer"]
    dialog.name.setText("")
    qtbot.keyClicks(dialog.name, name)
    qtbot.mouseClick(dialog.buttons.button(QDialogButtonBox.StandardButton.Ok),
                     Qt.MouseButton.LeftButton)
    assert window.controller.reviewer == name
    qtbot.waitUntil(window.isActiveWindow)


def test_a_draft_stays_with_the_reviewer_who_typed_it(qtbot, make_window, store, db_path):
    """The issue's case: as alice, C on a sample 4, a draft typed, moved away without judging;
    bob (Ctrl+Shift+R) opens the grid and rejects that sample 4: his verdict carries no word of
    alice's, and alice finds her draft again when she is back."""
    window = make_window(store, None, reviewer="alice")
    c = window.controller
    c.generate(Request("depressed", options=Options(samples=4)))
    fourth = Target(c.items[2].id, 3)
    c.go_to(fourth)
    key(qtbot, window, Qt.Key.Key_C)
    qtbot.keyClicks(window.comment, "draft on s4")
    qtbot.keyClick(window.comment, Qt.Key.Key_Return)
    key(qtbot, window, Qt.Key.Key_Right)  # away, without judging
    assert c.current_target != fourth

    switch_reviewer(qtbot, window, "bob")
    c.go_to(fourth)
    assert window.comment.text() == ""  # not alice's draft
    key(qtbot, window, Qt.Key.Key_G)
    cell = next(cell for cell in window.grid.cells if cell.target == fourth)
    qtbot.mouseClick(cell.buttons["reject"], Qt.MouseButton.LeftButton)
    with Store.open(db_path) as other:
        rows = [(v.reviewer, v.target, v.verdict, v.comment) for v in other.history()]
    assert rows == [("bob", fourth, "reject", None)]

    key(qtbot, window, Qt.Key.Key_G)
    switch_reviewer(qtbot, window, "alice")
    c.go_to(fourth)
    assert window.comment.text() == "draft on s4"  # kept for her, never carried over
    key(qtbot, window, Qt.Key.Key_A)
    with Store.open(db_path) as other:
        assert [(v.reviewer, v.comment) for v in other.history()][-1] == ("alice", "draft on s4")


def test_the_export_dialog_of_a_reviewer_holds_only_what_they_may_see(qtbot, make_window, store,
                                                                        db_path, tmp_path):
    """alice approves samples 1 and 2 of the first candidate; bob judged sample 2 only: his
    export holds sample 2, not alice's approval of sample 1, which he has not judged."""
    window = make_window(store, None, reviewer="lena")
    c = window.controller
    c.generate(Request("depressed", options=Options(samples=2)))
    one, two = c.targets[0], c.targets[1]
    store.store.record_verdict("alice", one, "approve")
    store.store.record_verdict("alice", two, "approve")
    store.store.record_verdict("bob", two, "approve")
    switch_reviewer(qtbot, window, "bob")
    key(qtbot, window, Qt.Key.Key_E, Qt.KeyboardModifier.ControlModifier)
    dialog = window.dialogs["export"]
    assert "1 approved sample(s)" in dialog.summary.text()
    assert "bob" in dialog.scope.text() and "judged" in dialog.scope.text()
    out = tmp_path / "bob"
    dialog.folder.setText(str(out))
    qtbot.mouseClick(dialog.export_button, Qt.MouseButton.LeftButton)
    assert [p.name for p in sorted(out.glob("*.fap"))] == [
        f"depressed_{c.items[0].key}_sample2.fap"]
    dialog.close()

    switch_reviewer(qtbot, window, "lena")  # she stored the review's first request: its lead
    window.toggle_lead_view(True)
    window.panel.question.button(QMessageBox.StandardButton.Yes).click()
    key(qtbot, window, Qt.Key.Key_E, Qt.KeyboardModifier.ControlModifier)
    dialog = window.dialogs["export"]
    assert "2 approved sample(s)" in dialog.summary.text() and "lead view" in dialog.scope.text()


def _lead_action(window) -> QAction:
    return window.findChild(QAction, "action_toggle_lead_view")


def test_on_a_file_the_lead_view_is_the_reviews_leads_asked_and_recorded(qtbot, make_window, store,
                                                                          db_path, errors):
    """On a file the lead is who stored its first request (lena): bob's Ctrl+Shift+L is refused
    and shows nothing; lena's asks first, and is recorded when she says yes."""
    window = make_window(store, None, reviewer="lena")
    c = window.controller
    c.generate(Request("depressed", options=Options(samples=2)))
    first = c.targets[0]
    store.store.record_verdict("alice", first, "approve")
    switch_reviewer(qtbot, window, "bob")
    lead = _lead_action(window)
    key(qtbot, window, Qt.Key.Key_L,
        Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
    qtbot.waitUntil(lambda: bool(errors.messages))
    assert "lena" in errors.messages[-1] and "first request" in errors.messages[-1]
    assert not lead.isChecked() and not c.statuses.lead_view
    assert window.list._items[first].text(2) == "hidden"
    with Store.open(db_path) as other:
        assert other.lead_views() == []

    errors.box.close()
    with qtbot.waitActive(window):
        window.activateWindow()
    switch_reviewer(qtbot, window, "lena")
    key(qtbot, window, Qt.Key.Key_L,
        Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
    question = window.panel.question
    assert question.isVisible() and "recorded" in question.text() and "lena" in question.text()
    assert not c.statuses.lead_view and window.list._items[first].text(2) == "hidden"
    question.button(QMessageBox.StandardButton.Cancel).click()
    assert not lead.isChecked() and not c.statuses.lead_view
    key(qtbot, window, Qt.Key.Key_L,
        Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
    window.panel.question.button(QMessageBox.StandardButton.Yes).click()
    assert lead.isChecked() and window.list._items[first].text(2) == "approved"
    key(qtbot, window, Qt.Key.Key_L,
        Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)  # off: no question
    assert not lead.isChecked() and window.list._items[first].text(2) == "hidden"
    with Store.open(db_path) as other:
        assert [(v.reviewer, v.shown) for v in other.lead_views()] == [("lena", True),
                                                                      ("lena", False)]


def test_on_a_server_the_lead_view_is_a_lead_roles_only(qtbot, make_window, panel, errors):
    """The role's membership decides (lena's role leads; the requests are the owner's)."""
    admin, urls = panel
    with Store.open(urls["bob"]) as bob:
        bob.record_verdict("bob", "1/1", "approve")
    anna = make_window(StoreAdapter.open(urls["anna"]), None, reviewer="anna")
    _lead_action(anna).trigger()  # View > Lead view
    qtbot.waitUntil(lambda: bool(errors.messages))
    assert "only a lead of the panel reads everything" in errors.messages[-1]
    assert not anna.controller.statuses.lead_view and anna.panel.question is None
    assert anna.controller.status(Target(1, 0)).status == "hidden"
    with pytest.raises(FapreviewError) as refused:  # another name on anna's role: nothing changes
        anna.set_reviewer("bob")
    assert "anna" in str(refused.value) and anna.controller.reviewer == "anna"
    assert anna.controller.store.reader.viewer == "anna"
    anna.controller.store.close()
    errors.box.close()

    lena = make_window(StoreAdapter.open(urls["lena"]), None, reviewer="lena")
    assert lena.controller.status(Target(1, 0)).status == "hidden"
    lena.toggle_lead_view(True)
    lena.panel.question.button(QMessageBox.StandardButton.Yes).click()
    assert lena.controller.status(Target(1, 0)).status == "approved"
    with Store.open(admin) as owner:
        assert [(v.reviewer, v.shown) for v in owner.lead_views()] == [("lena", True)]
    lena.controller.store.close()
