"""Rough edges found in use, in the real window (offscreen, real store, real renders): Generate
pressed twice, comments and their sample, the Clamp option and messages without flags, one
numbering, the status's reason, the grid's first page, Xface's view and the export's player."""

from __future__ import annotations

import subprocess
import sys

from PySide6.QtCore import QEvent, QPoint, Qt
from PySide6.QtGui import QHelpEvent
from PySide6.QtWidgets import QApplication, QToolTip

from fapreview.core.fapfile import read_fap
from fapreview.core.players import XFACE_ZERO
from fapreview.review.store import Store


def key(qtbot, window, k, modifier=Qt.KeyboardModifier.NoModifier) -> None:
    qtbot.keyClick(window.face, k, modifier)


def generate(qtbot, window, word: str, samples: int) -> None:
    window.form.set_term(word)
    window.form.samples.setValue(samples)
    key(qtbot, window, Qt.Key.Key_Return, Qt.KeyboardModifier.ControlModifier)


def test_generate_twice_stores_once_and_offers_the_first(qtbot, make_window, store, render,
                                                        db_path, errors):
    window = make_window(store, render, reviewer="ann")
    generate(qtbot, window, "depressed", 2)
    c = window.controller
    first = c.current_target
    key(qtbot, window, Qt.Key.Key_Right)
    generate(qtbot, window, "depressed", 2)  # Ctrl+Return again: the same request
    with Store.open(db_path) as other:
        assert len(other.candidates()) == 4  # not 8: no silent duplicate
    box = window.dialogs["already_stored"]
    assert box.isVisible() and "already stored as request 1" in box.text()
    assert "--" not in box.text() and errors.messages == []
    qtbot.mouseClick(box.go_button, Qt.MouseButton.LeftButton)
    assert c.current_target == first


def test_a_comment_stays_with_its_sample_and_undo_gives_it_back(qtbot, make_window, store,
                                                               render, db_path):
    window = make_window(store, render, reviewer="bo")
    generate(qtbot, window, "depressed", 3)
    c = window.controller
    one, two = c.targets[0], c.targets[1]
    key(qtbot, window, Qt.Key.Key_C)
    qtbot.keyClicks(window.comment, "brows too high")
    qtbot.keyClick(window.comment, Qt.Key.Key_Return)
    key(qtbot, window, Qt.Key.Key_Right)        # move away: the field is sample 2's, empty
    assert window.comment.text() == ""
    key(qtbot, window, Qt.Key.Key_R)            # sample 2 judged without the comment
    key(qtbot, window, Qt.Key.Key_Left)
    key(qtbot, window, Qt.Key.Key_Left)
    assert c.current_target == one and window.comment.text() == "brows too high"
    key(qtbot, window, Qt.Key.Key_A)            # sample 1 judged with its comment
    assert window.comment.text() == ""
    with Store.open(db_path) as other:
        comments = {(r.target.candidate_id, r.target.sample_index): r.comment
                    for r in other.history(reviewer="bo")}
    assert comments == {one: "brows too high", two: None}
    assert c.current_target == two  # moved on: the same candidate, so its comment is shown
    assert "Latest comment: bo (approve, sample 1): brows too high" in window.header.text()
    key(qtbot, window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert c.current_target == one and window.comment.text() == "brows too high"
    assert "bo (approve, undone, sample 1): brows too high" in window.header.toolTip()
    assert "Latest comment" not in window.header.text()  # it follows the undo


def test_clamp_is_in_the_form_and_messages_name_no_flag(qtbot, make_window, store, errors):
    window = make_window(store, None, reviewer="cy")
    window.form.set_term("depressed")
    window.form.pair1.setCurrentText("joy")
    window.form.pair2.setCurrentText("surprise")  # an arc far from depressed
    window.form.samples.setValue(1)
    key(qtbot, window, Qt.Key.Key_Return, Qt.KeyboardModifier.ControlModifier)
    qtbot.waitUntil(lambda: bool(errors.messages))
    assert "not on the arc" in errors.messages[-1] and "clamp" in errors.messages[-1]
    assert "--" not in errors.messages[-1]
    assert window.controller.items == []
    window.form.clamp.setChecked(True)
    errors.box.close()  # the expert reads the message and closes it
    with qtbot.waitActive(window):
        window.activateWindow()
    key(qtbot, window, Qt.Key.Key_Return, Qt.KeyboardModifier.ControlModifier)
    assert len(window.controller.items) == 4 and window.form.options().clamp
    c = window.controller
    trace = c.candidate(c.items[0].id).trace
    assert any("clamped" in note for e in trace.values() for note in e.notes)


def test_the_status_bar_counts_samples_from_one(qtbot, make_window, store):
    window = make_window(store, None, reviewer="dee")
    generate(qtbot, window, "depressed", 2)
    key_text = window.controller.items[0].label
    key(qtbot, window, Qt.Key.Key_A)
    assert window.status.currentMessage() == f"approve stored for {key_text}, sample 1"
    key(qtbot, window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert window.status.currentMessage() == (f"undid your approve of {key_text}, sample 1, "
                                              "given just now")


def test_the_header_says_why_a_candidate_is_approved(qtbot, make_window, store):
    window = make_window(store, None, reviewer="eve")
    generate(qtbot, window, "depressed", 2)
    key(qtbot, window, Qt.Key.Key_R)  # sample 1 rejected
    key(qtbot, window, Qt.Key.Key_A)  # sample 2 approved
    c = window.controller
    c.go_to(c.targets[1])
    assert "— approved: approved by eve (majority) (2/8)" in window.header.text()
    tree = window.list.tree
    top = tree.topLevelItem(0)
    assert top.text(2) == "approved"
    rect = tree.visualItemRect(top)
    pos = QPoint(tree.header().sectionPosition(2) + 5, rect.center().y())
    QApplication.sendEvent(tree.viewport(), QHelpEvent(QEvent.Type.ToolTip, pos,
                                                       tree.viewport().mapToGlobal(pos)))
    assert QToolTip.text() == ("approved: sample 2 approved by eve (majority); sample 1 rejected "
                               "by eve")


def test_the_first_grid_shows_the_renders_already_made(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="fay")
    generate(qtbot, window, "depressed", 4)
    qtbot.waitUntil(lambda: window.form.progress.value() == window.form.progress.maximum() > 1,
                    timeout=120000)
    key(qtbot, window, Qt.Key.Key_G)
    cells = [cell for cell in window.grid.cells if cell.target is not None]
    assert len(cells) == 4
    # every face is one the background rendered: at hand the moment the grid opens
    assert all(window.queue.cached(cell.face.wanted) is not None for cell in cells)
    qtbot.wait(1)
    assert all(cell.face.showing_wanted for cell in cells)


def test_the_view_as_xface_shows_it(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="gus")
    generate(qtbot, window, "depressed", 1)
    values = dict(window.face.wanted.values)
    assert 52 not in values
    window.review.xface.click()
    assert window.controller.display.player == "xface"
    assert dict(window.face.wanted.values)[52] == values[5]
    assert "As Xface shows it: FAP 52 from 5" in window.header.text()
    qtbot.waitUntil(lambda: window.face.showing_wanted, timeout=30000)
    key(qtbot, window, Qt.Key.Key_X)
    assert window.controller.display.player == "generic" and not window.review.xface.isChecked()


def test_the_export_dialog_writes_for_a_player(qtbot, make_window, store, tmp_path, errors):
    window = make_window(store, None, reviewer="hal")
    generate(qtbot, window, "depressed", 1)
    key(qtbot, window, Qt.Key.Key_A)
    key(qtbot, window, Qt.Key.Key_E, Qt.KeyboardModifier.ControlModifier)
    dialog = window.dialogs["export"]
    dialog.player.setCurrentText("xface")
    assert "for xface" in dialog.summary.text()
    dialog.folder.setText(str(tmp_path / "x"))
    qtbot.mouseClick(dialog.export_button, Qt.MouseButton.LeftButton)
    assert errors.messages == []
    (fap,) = (tmp_path / "x").glob("*.fap")
    assert fap.name == "depressed_fear0+sadness0_sample1.fap"
    assert read_fap(fap, player="xface").frames[0].values[52] == XFACE_ZERO


def test_the_window_does_not_import_the_editors_sliders_before_they_are_needed() -> None:
    code = ("import sys; import fapreview.app.widgets.window; "
            "print('superqt' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "False", out.stderr
