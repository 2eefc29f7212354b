"""Ctrl+Z in the real window (offscreen, a real SQLite file, the real command line beside it): in
the Correct tab it undoes the editor's own last edit and never a verdict; a verdict is undone only
where verdicts are shown (the review and the compare grid), the window says which, and asks first
when that verdict was not given in this window; the header's latest comment follows the undo."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QMessageBox

from fapreview.cli.main import main
from fapreview.core.generate import Options, Request
from fapreview.review.store import Store

CTRL = Qt.KeyboardModifier.ControlModifier


def key(qtbot, widget, k, modifier=Qt.KeyboardModifier.NoModifier) -> None:
    qtbot.keyClick(widget, k, modifier)


def _history(db_path) -> list[tuple[str, str, str, str | None]]:
    with Store.open(db_path) as other:
        return [(v.reviewer, str(v.target), v.action, v.verdict) for v in other.history()]


def test_ctrl_z_in_the_correct_tab_undoes_the_edit_not_a_verdict(qtbot, make_window, store,
                                                                  db_path, monkeypatch):
    """The issue's case: a CLI approval earlier; the Correct tab, a bound typed, the face clicked,
    Ctrl+Z: the edit goes, the approval stays."""
    window = make_window(store, None, reviewer="ann")
    c = window.controller
    c.generate(Request("depressed", options=Options(samples=2)))
    monkeypatch.delenv("FAPREVIEW_REVIEWER", raising=False)
    assert main(["review", "approve", "1/1", "--reviewer", "ann", "--db", str(db_path)]) == 0
    c.reload()
    key(qtbot, window.face, Qt.Key.Key_E)
    panel = window.editor
    lo, hi = panel.editor.ranges[3]
    bound = panel.rows[3].slider._handle_labels[1]  # the upper bound's own field
    qtbot.mouseClick(bound, Qt.MouseButton.LeftButton)
    bound.selectAll()
    qtbot.keyClicks(bound, str(hi + 100))
    key(qtbot, bound, Qt.Key.Key_Return)
    assert panel.editor.ranges[3] == (lo, hi + 100)
    qtbot.mouseClick(panel.corrected, Qt.MouseButton.LeftButton)
    key(qtbot, panel.corrected, Qt.Key.Key_Z, CTRL)
    assert panel.editor.ranges[3] == (lo, hi)  # the edit is undone...
    assert panel.rows[3].slider.value() == (lo, hi)
    assert "undid" in panel.message.text() and "FAP 3" in panel.message.text()
    assert _history(db_path) == [("ann", "1/1", "verdict", "approve")]  # ...the verdict stays
    key(qtbot, panel.corrected, Qt.Key.Key_Z, CTRL)
    assert "nothing to undo in the editor" in panel.message.text()
    assert _history(db_path) == [("ann", "1/1", "verdict", "approve")]

    window.show_results()  # no verdict is shown here either
    key(qtbot, window.tabs, Qt.Key.Key_Z, CTRL)
    assert "Review and Compare" in window.status.currentMessage()
    assert _history(db_path) == [("ann", "1/1", "verdict", "approve")]

    window.tabs.setCurrentWidget(window.review)  # where verdicts are shown: asked first, as the
    key(qtbot, window.face, Qt.Key.Key_Z, CTRL)  # approval was not given in this window
    question = window.undo_action.question
    assert question.isVisible()
    assert f"approve of {c.describe(c.targets[0])}" in question.text()
    assert "not in this window" in question.text()
    assert _history(db_path) == [("ann", "1/1", "verdict", "approve")]
    question.button(QMessageBox.StandardButton.Yes).click()
    assert [h[2] for h in _history(db_path)] == ["verdict", "undo"]
    assert c.current_target == c.targets[0]
    said = f"your approve of {c.describe(c.targets[0])}"
    assert f"Undone: {said}" in window.header.text()
    assert f"undid {said}" in window.status.currentMessage()


def test_a_verdict_of_this_window_is_undone_at_once_and_named(qtbot, make_window, store, db_path):
    window = make_window(store, None, reviewer="bo")
    c = window.controller
    c.generate(Request("depressed", options=Options(samples=3)))
    one, two = c.targets[0], c.targets[1]
    key(qtbot, window.face, Qt.Key.Key_A)
    key(qtbot, window.face, Qt.Key.Key_R)
    key(qtbot, window.face, Qt.Key.Key_G)  # the compare grid shows verdicts too
    key(qtbot, window.grid, Qt.Key.Key_Z, CTRL)
    assert [h[2:] for h in _history(db_path)] == [("verdict", "approve"), ("verdict", "reject"),
                                                  ("undo", None)]
    assert c.current_target == two and c.status(two).mine is None
    assert window.status.currentMessage() == f"undid your reject of {c.describe(two)}, given just now"
    assert window.undo_action.question is None  # given here a moment ago: no question
    assert c.status(one).mine == "approve"


def test_the_latest_comment_follows_an_undo(qtbot, make_window, store):
    window = make_window(store, None, reviewer="bo")
    c = window.controller
    c.generate(Request("depressed", options=Options(samples=3)))
    key(qtbot, window.face, Qt.Key.Key_C)
    qtbot.keyClicks(window.comment, "brows too high")
    key(qtbot, window.comment, Qt.Key.Key_Return)
    key(qtbot, window.face, Qt.Key.Key_A)
    assert "Latest comment: bo (approve, sample 1): brows too high" in window.header.text()
    key(qtbot, window.face, Qt.Key.Key_Z, CTRL)
    assert window.comment.text() == "brows too high"  # back in the field, not in the header
    assert "Latest comment" not in window.header.text()
    assert "bo (approve, undone, sample 1): brows too high" in window.header.toolTip()
    key(qtbot, window.face, Qt.Key.Key_R)
    assert "Latest comment: bo (reject, sample 1): brows too high" in window.header.text()
