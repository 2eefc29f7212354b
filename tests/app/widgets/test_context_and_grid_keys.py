"""Judging in context: K shows the neutral face and the two parent profiles beside the candidate
(rendered at their range centres, in the same view); in the compare grid the arrows move the
selection, A/R/S judge the selected face and Return enlarges it; the sample spread is a request
option; F1 lists all of it."""

from __future__ import annotations

from PySide6.QtCore import Qt
from test_review_flow import generate_word, key, wait_render

from fapreview.app.model.context import context_faces
from fapreview.app.model.shortcuts import help_rows
from fapreview.core.generate import Options, Request
from fapreview.core.review_terms import Target


def test_k_shows_neutral_and_the_parents_beside_the_candidate(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="eli")
    generate_word(qtbot, window, "depressed", samples=1)
    wait_render(qtbot, window)
    c, review = window.controller, window.review
    assert not any(v.isVisible() for v in review.context)
    key(qtbot, window, Qt.Key.Key_K)
    assert review.context_box.isChecked()
    faces = context_faces(c.current_candidate, c.library, c.display.view)
    assert [v.caption.text() for v in review.context] == [f.caption for f in faces]
    assert [f.caption for f in faces] == ["neutral", "fear-0 (centres)", "sadness-0 (centres)"]
    qtbot.waitUntil(lambda: all(v.face.showing_wanted for v in review.context), timeout=30000)
    key(qtbot, window, Qt.Key.Key_V)  # the same view for all of them
    assert {v.face.wanted.view for v in review.context} == {"three-quarter"}
    key(qtbot, window, Qt.Key.Key_K)
    assert not any(v.isVisible() for v in review.context)


def test_grid_keys_move_judge_and_enlarge(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="fay")
    generate_word(qtbot, window, "sad", samples=5)
    c = window.controller
    cand = c.current_candidate
    key(qtbot, window, Qt.Key.Key_G)
    assert window.tabs.currentWidget() is window.grid and window.grid.hasFocus()

    def key_(k):  # the keys go where the focus is: the grid
        qtbot.keyClick(window.grid, k)
    key_(Qt.Key.Key_Right)
    assert c.current_target == (cand.id, 1)
    key_(Qt.Key.Key_Down)  # one row of the 3x3 grid
    assert c.current_target == (cand.id, 4)
    key_(Qt.Key.Key_Down)  # no row below: stays
    assert c.current_target == (cand.id, 4)
    assert [cell.target for cell in window.grid.cells if cell.face.border is not None
            and cell.face.border.name() == "#4dabf7"] == [(cand.id, 4)]
    key_(Qt.Key.Key_A)  # the selection stays where the reviewer put it
    assert c.status(Target(cand.id, 4)).mine == "approve" and c.current_target == (cand.id, 4)
    key_(Qt.Key.Key_Left)
    key_(Qt.Key.Key_R)
    assert c.status(Target(cand.id, 3)).mine == "reject" and c.current_target == (cand.id, 3)
    key_(Qt.Key.Key_Up)
    key_(Qt.Key.Key_S)
    assert c.status(Target(cand.id, 0)).mine == "skip"
    key_(Qt.Key.Key_Return)
    assert window.tabs.currentWidget() is window.review and c.current_target == (cand.id, 0)
    rows = dict(help_rows())
    assert "Return (compare grid)" in rows and "Arrows (compare grid)" in rows
    assert any(k == "K" for k in rows) and any(k == "P" for k in rows)


def test_right_a_right_r_judges_the_faces_the_reviewer_meant(qtbot, make_window, store):
    """The issue's case: in the grid, "Right, A, Right, R" approves the second face and rejects
    the third (the selection moved on after A, so R rejected the fourth); with the grid's setting
    to move on, each verdict moves the border to the next face, and the status bar says so."""
    window = make_window(store, None, reviewer="fay")
    c = window.controller
    c.generate(Request("sad", options=Options(samples=5)))
    cand = c.current_candidate
    key(qtbot, window, Qt.Key.Key_G)
    for k in (Qt.Key.Key_Right, Qt.Key.Key_A, Qt.Key.Key_Right, Qt.Key.Key_R):
        qtbot.keyClick(window.grid, k)
    assert [c.status(Target(cand.id, i)).mine for i in range(5)] == [
        None, "approve", "reject", None, None]
    assert c.current_target == (cand.id, 2)

    assert not window.grid.advance.isChecked()  # moving on is a setting, off by default
    window.grid.advance.setChecked(True)
    qtbot.keyClick(window.grid, Qt.Key.Key_S)  # the third again, then the border moves on
    assert c.status(Target(cand.id, 2)).mine == "skip" and c.current_target == (cand.id, 3)
    assert [cell.target for cell in window.grid.cells if cell.face.border is not None
            and cell.face.border.name() == "#4dabf7"] == [(cand.id, 3)]
    assert "sample 4" in window.status.currentMessage()
    qtbot.keyClick(window.grid, Qt.Key.Key_A)
    qtbot.keyClick(window.grid, Qt.Key.Key_A)  # the last face: the grid stays on its candidate
    assert c.current_candidate.id == cand.id and c.status(Target(cand.id, 4)).mine == "approve"


def test_the_sample_spread_is_a_request_option(qtbot, make_window, store):
    window = make_window(store, None, reviewer="gus")
    window.form.set_term("sad")
    window.form.sigma_divisor.setValue(12.0)
    assert window.form.request().options.sigma_divisor == 12.0
