"""Failures become messages that say what to do, and the window stays usable: no GL back-end (a
render service that cannot start), a foreign or locked database, a failed export."""

from __future__ import annotations

import sqlite3

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction

from fapreview.app.adapters.render import RenderAdapter


def key(qtbot, window, k, modifier=Qt.KeyboardModifier.NoModifier) -> None:
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow)
    window.face.setFocus()
    qtbot.keyClick(window.face, k, modifier)


def generate(window, word: str = "sad", samples: int = 2) -> None:
    window.form.set_term(word)
    window.form.samples.setValue(samples)
    window.generate()


def test_renderer_that_cannot_start_is_a_message_and_review_goes_on(qtbot, make_window, store,
                                                                      tmp_path, errors):
    # A real render service pointed at a head directory that does not exist fails to start, as
    # it does without a GL back-end: the window says so and review works without pictures.
    broken = RenderAdapter(tmp_path / "no-such-head")
    try:
        window = make_window(store, broken, reviewer="ann")
        qtbot.waitUntil(lambda: len(errors.messages) >= 1, timeout=20000)
        assert "Rendering is unavailable" in window.face.placeholder
        assert errors.box is not None and errors.box.isVisible()
        errors.box.close()
        generate(window)
        key(qtbot, window, Qt.Key.Key_A)
        assert window.controller.status(window.controller.targets[0]).mine == "approve"
        assert window.table.rowCount() > 0
    finally:
        broken.close()


def test_foreign_database_is_refused_and_the_open_one_stays(qtbot, make_window, store, render,
                                                            tmp_path, errors):
    window = make_window(store, render, reviewer="ben")
    foreign = tmp_path / "other.sqlite3"
    con = sqlite3.connect(foreign)
    con.execute("CREATE TABLE photos (id INTEGER)")
    con.commit()
    con.close()
    before = foreign.read_bytes()
    with errors.reporting():
        window.open_database(str(foreign))
    qtbot.waitUntil(lambda: bool(errors.messages))
    assert str(foreign) in errors.messages[0] and "fapreview" in errors.messages[0]
    assert foreign.read_bytes() == before  # left untouched
    assert window.controller.store is store
    errors.box.close()
    generate(window)
    key(qtbot, window, Qt.Key.Key_R)
    assert window.controller.status(window.controller.targets[0]).mine == "reject"


def test_open_another_database(qtbot, make_window, store, render, tmp_path):
    window = make_window(store, render, reviewer="cat")
    generate(window)
    window.open_database(str(tmp_path / "second.sqlite3"))
    assert window.controller.store.path == tmp_path / "second.sqlite3"
    assert window.controller.items == []
    assert "second.sqlite3" in window.windowTitle()
    window.controller.store.close()


def test_locked_database_is_a_message_and_the_verdict_can_be_given_again(
        qtbot, make_window, store, render, db_path, errors, monkeypatch):
    from fapreview.app.adapters.store import INTERACTIVE_PATIENCE

    assert store.store.db.patience == INTERACTIVE_PATIENCE  # the app does not wait 30 s
    store.store.db.patience = 0.5  # keep the test short
    window = make_window(store, render, reviewer="dan")
    generate(window)
    holder = sqlite3.connect(db_path, timeout=0.1)
    holder.execute("BEGIN EXCLUSIVE")
    try:
        key(qtbot, window, Qt.Key.Key_A)
        qtbot.waitUntil(lambda: bool(errors.messages), timeout=10000)
        assert "busy" in errors.messages[0] or "locked" in errors.messages[0]
        assert window.controller.status(window.controller.targets[0]).mine is None
        assert window.controller.current_target == window.controller.targets[0]
    finally:
        holder.rollback()
        holder.close()
    errors.box.close()
    key(qtbot, window, Qt.Key.Key_A)
    assert window.controller.status(window.controller.targets[0]).mine == "approve"


def test_failed_export_says_why_and_leaves_the_window_usable(qtbot, make_window, store, render,
                                                             tmp_path, errors):
    window = make_window(store, render, reviewer="eli")
    generate(window)
    key(qtbot, window, Qt.Key.Key_A)
    window.export()
    dialog = window.dialogs["export"]
    taken = tmp_path / "taken"
    taken.mkdir()
    (taken / "thesis.docx").write_text("not ours")
    dialog.folder.setText(str(taken))
    qtbot.mouseClick(dialog.export_button, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: bool(errors.messages))
    assert str(taken) in errors.messages[0]
    assert sorted(p.name for p in taken.iterdir()) == ["thesis.docx"]
    dialog.folder.setText(str(tmp_path / "fresh"))
    qtbot.mouseClick(dialog.export_button, Qt.MouseButton.LeftButton)
    assert len(list((tmp_path / "fresh").glob("*.fap"))) == 1


def test_export_with_nothing_approved_says_so(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="fay")
    generate(window)
    window.export()
    dialog = window.dialogs["export"]
    assert "nothing is approved" in dialog.summary.text()
    assert not dialog.export_button.isEnabled()


def test_actions_without_a_database_explain(qtbot, make_window, errors):
    window = make_window(None, None, reviewer="gus")
    window.findChild(QAction, "action_approve").trigger()
    window.findChild(QAction, "action_export").trigger()
    qtbot.waitUntil(lambda: len(errors.messages) >= 2)
    assert all("Open database" in m for m in errors.messages)
