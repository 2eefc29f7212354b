"""End to end, as an expert works: choose a reviewer, generate candidates for a word, judge them
with the keyboard, undo one, compare samples, export; the export holds exactly what was approved."""

from __future__ import annotations

import re
import sqlite3

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QDialogButtonBox, QMessageBox

from fapreview.app.model.shortcuts import SHORTCUTS, help_rows
from fapreview.app.widgets.help_dialog import HelpDialog
from fapreview.core.review_terms import Target
from fapreview.review.store import Store


def wait_render(qtbot, window, timeout: int = 20000) -> None:
    qtbot.waitUntil(lambda: window.face.showing_wanted, timeout=timeout)


def key(qtbot, window, k, modifier=Qt.KeyboardModifier.NoModifier) -> None:
    qtbot.keyClick(window.face, k, modifier)


def generate_word(qtbot, window, word: str, samples: int) -> None:
    window.form.search.setFocus()
    qtbot.keyClicks(window.form.search, word)
    qtbot.keyClick(window.form.search, Qt.Key.Key_Return)
    assert window.form.term == word
    window.form.samples.setValue(samples)
    qtbot.mouseClick(window.form.generate_button, Qt.MouseButton.LeftButton)


def test_reviewer_generate_judge_undo_compare_export(qtbot, make_window, store, render, db_path,
                                                     tmp_path, errors):
    window = make_window(store, render)
    c = window.controller

    # Reviewer: pick or create on start.
    dialog = window.choose_reviewer()
    qtbot.keyClicks(dialog.name, "ada")
    qtbot.mouseClick(dialog.buttons.button(QDialogButtonBox.StandardButton.Ok),
                     Qt.MouseButton.LeftButton)
    assert c.reviewer == "ada"
    qtbot.waitUntil(window.isActiveWindow)
    assert "ada" in window.windowTitle()

    # Request: a word from the searchable lexicon; generate stores and renders in the background.
    generate_word(qtbot, window, "depressed", samples=3)
    assert len(c.items) == 4 and len(c.targets) == 12
    assert c.current_target == (c.items[0].id, 0)
    wait_render(qtbot, window)
    assert window.table.rowCount() == len(c.candidate(c.items[0].id).faps)
    assert window.table.item(0, 3).text() != ""  # the sampled value (asked)
    assert window.table.item(0, 5).text().startswith("rule")  # the rule from the trace
    qtbot.waitUntil(lambda: window.form.progress.value() == window.form.progress.maximum(),
                    timeout=60000)

    # Judge with the keyboard; every verdict moves on to the next sample.
    t = c.targets
    key(qtbot, window, Qt.Key.Key_A)                      # t0 approve
    assert c.current_target == t[1]
    key(qtbot, window, Qt.Key.Key_R)                      # t1 reject
    key(qtbot, window, Qt.Key.Key_C)                      # comment, then approve t2
    assert window.comment.hasFocus()
    qtbot.keyClicks(window.comment, "brows too high")
    qtbot.keyClick(window.comment, Qt.Key.Key_Return)
    assert window.face.hasFocus()
    key(qtbot, window, Qt.Key.Key_A)                      # t2 approve, with the comment
    key(qtbot, window, Qt.Key.Key_S)                      # t3 skip
    assert c.current_target == t[4]
    key(qtbot, window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)  # undo the skip
    assert c.current_target == t[3]
    assert c.status(t[3]).mine is None
    key(qtbot, window, Qt.Key.Key_Right)
    assert c.current_target == t[4]
    key(qtbot, window, Qt.Key.Key_Left)
    key(qtbot, window, Qt.Key.Key_Left)
    assert c.current_target == t[2]
    key(qtbot, window, Qt.Key.Key_Down)
    assert c.current_target == (c.items[1].id, 0)
    key(qtbot, window, Qt.Key.Key_Up)
    assert c.current_target == t[0]

    # Stored the moment they were given: a second connection sees them, window still open.
    with Store.open(db_path) as other:
        rows = [(r.target.candidate_id, r.target.sample_index, r.action, r.verdict, r.comment)
                for r in other.history(reviewer="ada")]
    cid0, cid1 = c.items[0].id, c.items[1].id
    assert rows == [(cid0, 0, "verdict", "approve", None), (cid0, 1, "verdict", "reject", None),
                    (cid0, 2, "verdict", "approve", "brows too high"),
                    (cid1, 0, "verdict", "skip", None), (cid1, 0, "undo", None, None)]
    seconds = sqlite3.connect(db_path).execute(
        "SELECT seconds FROM verdicts WHERE action = 'verdict'").fetchall()
    assert all(s[0] is not None and s[0] >= 0 for s in seconds)

    # Hold Space for the neutral face; V and H change the view and the heat map.
    qtbot.keyPress(window.face, Qt.Key.Key_Space)
    assert c.display.neutral and window.face.wanted == c.display.neutral_key()
    wait_render(qtbot, window)
    qtbot.keyRelease(window.face, Qt.Key.Key_Space)
    assert not c.display.neutral and window.face.wanted == c.plan.key_for(c.current_target)
    key(qtbot, window, Qt.Key.Key_V)
    assert c.display.view == "three-quarter" and window.view_three.isChecked()
    wait_render(qtbot, window)
    key(qtbot, window, Qt.Key.Key_H)
    assert c.display.heatmap and window.heat.isChecked() and window.face.wanted.mode == "heatmap"
    wait_render(qtbot, window)
    key(qtbot, window, Qt.Key.Key_H)
    key(qtbot, window, Qt.Key.Key_V)
    assert c.display.view == "front" and not c.display.heatmap

    # Compare: all samples of the second candidate side by side, each with its own verdict.
    key(qtbot, window, Qt.Key.Key_Down)
    key(qtbot, window, Qt.Key.Key_G)
    assert window.tabs.currentWidget() is window.grid
    cand = c.current_candidate
    visible = [cell for cell in window.grid.cells if cell.target is not None]
    assert [cell.target for cell in visible] == [(cand.id, s.index) for s in cand.samples]
    assert len(window.grid.cells) == 9  # 3x3 by default
    qtbot.waitUntil(lambda: all(cell.face.showing_wanted for cell in visible), timeout=30000)
    qtbot.mouseClick(visible[1].buttons["approve"], Qt.MouseButton.LeftButton)
    qtbot.mouseClick(visible[2].buttons["reject"], Qt.MouseButton.LeftButton)
    assert c.status(Target(cand.id, 1)).mine == "approve"
    assert c.status(Target(cand.id, 2)).mine == "reject"
    assert "approve" in visible[1].caption.text()
    window.grid.rows.setValue(2)
    window.grid.cols.setValue(2)
    assert len(window.grid.cells) == 4
    qtbot.mouseClick(window.grid.cells[2].face, Qt.MouseButton.LeftButton)  # enlarge
    assert window.tabs.currentIndex() == 0 and c.current_target == (cand.id, 2)
    wait_render(qtbot, window)

    # The list shows each one's status and filters.
    window.list.filter.setCurrentText("approved")
    shown = {window.list.tree.topLevelItem(i).child(j).data(0, Qt.ItemDataRole.UserRole)
             for i in range(window.list.tree.topLevelItemCount())
             for j in range(window.list.tree.topLevelItem(i).childCount())}
    approved = {t for t in c.targets if c.status(t).status == "approved"}
    assert shown == approved == {(cid0, 0), (cid0, 2), (cand.id, 1)}
    window.list.filter.setCurrentText("all")

    # Export: exactly what was approved.
    key(qtbot, window, Qt.Key.Key_E, Qt.KeyboardModifier.ControlModifier)
    dialog = window.dialogs["export"]
    assert "3 approved sample(s)" in dialog.summary.text()
    out = tmp_path / "export"
    dialog.folder.setText(str(out))
    qtbot.mouseClick(dialog.export_button, Qt.MouseButton.LeftButton)
    assert "wrote" in dialog.outcome.text(), errors.messages
    faps = sorted(p.name for p in out.glob("*.fap"))
    ids = {item.key: item.id for item in c.items}  # files say what they hold: word, key, sample
    names = [re.search(r"^depressed_(.+)_sample(\d+)\.fap$", f) for f in faps]
    assert all(names), faps
    got = {(ids[m[1]], int(m[2]) - 1) for m in names if m}
    assert got == approved
    assert (out / "profiles.json").is_file() and (out / "summary.csv").is_file()
    assert errors.messages == []


def test_every_shortcut_is_listed_under_help(qtbot, make_window, store):
    window = make_window(store, None, reviewer="bo")
    listed = "\n".join(k for k, _ in help_rows())
    for sc in SHORTCUTS:
        assert all(k in listed for k in sc.keys)
        assert window.findChild(QAction, f"action_{sc.name}").shortcut().toString() == sc.keys[0]
    assert "Space" in listed
    key(qtbot, window, Qt.Key.Key_F1)
    assert isinstance(window.dialogs["help"], HelpDialog)
    assert window.dialogs["help"].table.rowCount() == len(help_rows())
    menus = [a.text() for a in window.menuBar().actions()]
    assert "Help" in menus


def test_wheel_click_highlights_the_pair_and_generates(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="cy")
    wheel = window.form.wheel
    wheel.resize(300, 300)
    # (a=1.5, e=2.5) is at 31 degrees, on the arc from joy (14) to surprise (50)
    pos = wheel.to_screen(1.5, 2.5).toPoint()
    qtbot.mouseClick(wheel, Qt.MouseButton.LeftButton, pos=pos)
    a, e = window.form.point
    assert abs(a - 1.5) < 0.1 and abs(e - 2.5) < 0.1
    assert set(wheel.pair) == {"joy", "surprise"}
    assert "between" in window.form.chosen.text()
    window.form.samples.setValue(1)
    key(qtbot, window, Qt.Key.Key_Return, Qt.KeyboardModifier.ControlModifier)
    # the head draws joy1+surprise1 less than asked (issue #19): asked first, stored once confirmed
    assert window.controller.items == []
    window.dialogs["reduced"].button(QMessageBox.StandardButton.Yes).click()
    assert len(window.controller.items) == 4
    assert window.controller.items[0].request_label.startswith("(")
    wait_render(qtbot, window)


def test_provisional_words_are_marked(qtbot, make_window, store):
    window = make_window(store, None, reviewer="dee")
    words = window.form.words
    texts = {words.item(i).data(Qt.ItemDataRole.UserRole): words.item(i) for i in range(words.count())}
    assert "provisional" in texts["guilty"].text() and texts["guilty"].font().italic()
    assert "provisional" not in texts["sad"].text()
    qtbot.keyClicks(window.form.search, "gui")
    visible = [t for t, item in texts.items() if not item.isHidden()]
    assert visible == ["guilty"]


def test_verdicts_survive_closing(qtbot, make_window, db_path, lexicon, library, render):
    from fapreview.app.adapters.store import StoreAdapter

    store = StoreAdapter.open(db_path)
    window = make_window(store, render, reviewer="eve")
    generate_word(qtbot, window, "sad", samples=2)
    key(qtbot, window, Qt.Key.Key_A)
    key(qtbot, window, Qt.Key.Key_R)
    window.close()
    store.close()
    again = StoreAdapter.open(db_path)
    try:
        window2 = make_window(again, render, reviewer="eve")
        c = window2.controller
        assert [c.status(t).mine for t in c.targets] == ["approve", "reject", None, None]
        assert c.current_target == c.targets[2]  # opens at the first one not judged yet
    finally:
        window2.close()
        again.close()


def test_faps_the_head_cannot_show_are_listed_not_dropped(qtbot, make_window, store, render,
                                                          tmp_path):
    import json

    from fapreview.core.library import load_library

    lib = tmp_path / "ear.json"  # (a tongue FAP until the head had a tongue)
    lib.write_text(json.dumps({"format": "fapreview-library", "version": 1, "profiles": [
        {"id": "sad-ear", "archetype": "sadness", "index": 0,
         "faps": {"3": [0, 200], "31": [-80, -20], "65": [10, 60]},
         "provenance": {"source": "a test profile with an ear FAP"}}]}))
    window = make_window(store, render, reviewer="tia", library_=load_library(lib))
    qtbot.waitUntil(lambda: bool(window.controller.display.cannot_show), timeout=20000)
    window.form.set_term("sad")
    window.form.samples.setValue(1)
    window.generate()
    assert "FAP 65 (not shown)" in window.dialogs["reduced"].text()  # asked before it is stored
    window.dialogs["reduced"].button(QMessageBox.StandardButton.Yes).click()
    assert "cannot show FAP 65" in window.header.text()
    rows = {window.table.item(i, 0).text(): window.table.item(i, 5).text()
            for i in range(window.table.rowCount())}
    assert "not shown by this head" in rows["65"]
    assert "not shown" not in rows["3"]
    wait_render(qtbot, window)


def test_what_the_head_cannot_show_is_asked_when_the_large_face_is_not_on_screen(
        qtbot, lexicon, library, store, render, errors):
    """The question waits for the first paint of the large face (asking builds the rig on the GUI
    thread, which the first render needs first); when that face is not on screen (another tab
    open, or the window not shown yet) no paint comes, and the first render to come back asks."""
    from fapreview.app.model.controller import ReviewController
    from fapreview.app.widgets.window import MainWindow

    controller = ReviewController(lexicon, library, store, "tia")
    window = MainWindow(controller, render, errors)  # never shown: the face is never painted
    qtbot.addWidget(window)
    qtbot.waitUntil(lambda: bool(controller.display.cannot_show), timeout=20000)
    assert not window.face.isVisible() and not window.renders.first_done
    assert 65 in controller.display.cannot_show  # an ear FAP: this head has no ears that move


def test_the_app_reads_the_review_once_at_start_as_its_reviewer(qtbot, db_path, errors, lexicon,
                                                                library, monkeypatch):
    """fapreview-app --db FILE --reviewer NAME: the statuses are read once, as NAME (reading them
    as nobody first, then again as NAME, doubled the start on a large review)."""
    from fapreview.app.adapters.store import StoreAdapter
    from fapreview.app.main import _make_window, build_parser
    from fapreview.core.generate import Options, Request, generate

    with Store.open(db_path) as store:
        store.add_result(generate(Request("depressed", options=Options(samples=2)), lexicon,
                                  library), "eve")
        store.record_verdict("eve", "1/1", "approve")
    reads: list = []
    real = StoreAdapter.changes

    def counted(self, reviewer, mark):
        reads.append((reviewer, mark))
        return real(self, reviewer, mark)

    monkeypatch.setattr(StoreAdapter, "changes", counted)
    args = build_parser().parse_args(["--no-render", "--db", str(db_path), "--reviewer", " Eve "])
    window = _make_window(args, (lexicon, library), None, errors)
    try:
        assert reads == [("eve", None)]  # "Eve" is the stored eve: names are compared without case
        c = window.controller
        assert c.reviewer == "eve" and c.current_target == c.targets[1]  # her queue: 1/1 is judged
        assert "— eve —" in window.windowTitle() and errors.messages == []
    finally:
        window.close()
        window.controller.close()
