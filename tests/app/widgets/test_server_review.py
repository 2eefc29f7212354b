"""The review window on a PostgreSQL server (issue #11), on the tests' real throwaway cluster: it
opens the server's URL in the background ("connecting to ..."), reviews as the role it connects
as, shows a verdict given in another process within a second, and, when the server stops under
it, says so, stays usable, keeps the verdicts given meanwhile and stores each exactly once when
the server is back. A verdict the server's rights refuse is shown and not sent again."""

from __future__ import annotations

import subprocess

import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QDialogButtonBox

from review_helpers import PYTHON
from fapreview.app.adapters.store import StoreAdapter
from fapreview.core.review_terms import Target
from fapreview.review.store import Store


def _history(admin: str) -> list[tuple[str, str, str | None, str | None]]:
    with Store.open(admin) as store:
        return [(v.reviewer, str(v.target), v.verdict, v.uuid) for v in store.history()]


def test_a_server_opens_in_the_background_as_its_role(qtbot, make_window, panel, errors):
    admin, urls = panel
    window = make_window(None, None)
    window.findChild(QAction, "action_open_database").trigger()  # File > Open database...
    dialog = window.dialogs["open"]
    assert not dialog.buttons.button(QDialogButtonBox.StandardButton.Open).isEnabled()
    dialog.target.setText(f"  {urls['anna']} ")
    dialog.accept()
    assert window.store_status.connecting == urls["anna"]
    assert f"connecting to {urls['anna']}..." in window.windowTitle()
    assert window.store_status.label.text() == f"connecting to {urls['anna']}..."
    qtbot.waitUntil(lambda: window.controller.store is not None, timeout=10000)
    assert window.windowTitle() == f"fapreview review — anna — {urls['anna']}"
    assert window.controller.reviewer == "anna" and window.store_status.label.text() == ""
    assert len(window.controller.items) == 3 and errors.messages == []
    window.approve()
    assert _history(admin)[0][:3] == ("anna", "1/1", "approve")


def test_an_unreachable_server_is_a_message_and_the_window_stays(qtbot, make_window, pg, errors):
    window = make_window(None, None, reviewer="anna")
    window.open_database(pg.url("no_such_database"))
    qtbot.waitUntil(lambda: bool(errors.messages), timeout=10000)
    assert "there is no database no_such_database on the review server" in errors.messages[0]
    assert window.controller.store is None and window.store_status.connecting is None
    assert "no database" in window.windowTitle()


_WRITER = r"""
import sys
from fapreview.review.store import Store
with Store.open(sys.argv[1]) as store:
    store.record_verdict("bob", "2", "reject")
    print("stored", flush=True)
"""


def test_a_verdict_from_another_process_shows_in_the_window(qtbot, make_window, panel):
    """Another process's committed verdict shows in this window's list by itself (how soon:
    tools/bench_app_store.py, "a verdict committed in another process -> its status shown")."""
    admin, urls = panel
    # the lead, whose role reads every verdict: a reviewer's would not read bob's on a face
    # it has not judged (test_server_blinding.py)
    window = make_window(StoreAdapter.open(urls["lena"]), None, reviewer="lena")
    c = window.controller
    c.set_lead_view(True)  # bob's verdict shows before lena has judged (no peeking otherwise)
    assert c.status(Target(2)).status == "pending"
    done = subprocess.run([PYTHON, "-c", _WRITER, urls["bob"]], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    qtbot.waitUntil(lambda: c.status(Target(2)).status == "rejected", timeout=20000)
    item = window.list.tree.topLevelItem(1)
    assert item.text(2) == "rejected" and c.status(Target(2)).mine is None
    window.controller.store.close()


def test_the_server_going_away_loses_and_duplicates_nothing(qtbot, make_window, panel, pg,
                                                            errors):
    admin, urls = panel
    window = make_window(StoreAdapter.open(urls["anna"]), None, reviewer="anna")
    c = window.controller
    window.approve()  # 1/1, stored at once
    pg.server.stop("immediate")
    try:
        window.reject()  # 1/2: the server is gone
        assert c.session.link.down is not None and len(c.session.outbox) == 1
        window.store_status.show()
        qtbot.waitUntil(lambda: bool(errors.messages))
        assert "cannot reach the review server" in errors.messages[0]
        assert "kept and sent when it is back" in errors.messages[0]
        assert errors.box is not None and not errors.box.isModal()  # a message, not a halt
        label = window.store_status.label.text()
        assert "out of reach since" in label and "1 verdict kept" in label
        qtbot.keyClick(window.face, Qt.Key.Key_Right)  # still usable: moving, judging
        window.skip()
        assert len(c.session.outbox) == 2 and c.status(Target(2, 0)).mine == "skip"
        window.close()  # refused once: verdicts are waiting
        assert window.isVisible()
        qtbot.waitUntil(lambda: "have not reached the review store yet" in errors.messages[-1])
    finally:
        pg.server.start()
    qtbot.waitUntil(lambda: c.session.link.down is None and not c.session.outbox, timeout=10000)
    qtbot.waitUntil(lambda: window.store_status.label.text() == "", timeout=2000)
    history = _history(admin)
    assert [h[:3] for h in history] == [("anna", "1/1", "approve"), ("anna", "1/2", "reject"),
                                        ("anna", "2/1", "skip")]
    assert len({h[3] for h in history}) == 3  # one UUID per act, each stored once
    assert (c.status(Target(1, 1)).mine, c.status(Target(1, 1)).status) == ("reject", "rejected")
    assert (c.status(Target(2, 0)).mine, c.status(Target(2, 0)).status) == ("skip", "pending")
    window.controller.store.close()


def test_a_verdict_the_servers_rights_refuse_is_shown_not_retried(qtbot, make_window, panel,
                                                                  errors):
    admin, urls = panel
    window = make_window(StoreAdapter.open(urls["anna"]), None, reviewer="anna")
    window.controller.reviewer = "bob"  # as if anna typed another reviewer's name
    with errors.reporting():
        window.approve()
    qtbot.waitUntil(lambda: bool(errors.messages))
    assert "a reviewer may record verdicts only under their own name (anna)" in errors.messages[0]
    assert not window.controller.session.outbox and window.controller.session.link.down is None
    window.store_status.tick()
    assert _history(admin) == []
    window.controller.store.close()


@pytest.mark.parametrize("how", ["--db", "FAPREVIEW_DB"])
def test_the_app_starts_on_a_server_url(qtbot, panel, errors, lexicon, library, monkeypatch, how):
    """fapreview-app --db URL (or $FAPREVIEW_DB=URL): the window is up at once, connecting; the
    reviewer is the role, with no dialog."""
    from fapreview.app.main import _make_window, build_parser

    admin, urls = panel
    argv = ["--no-render"]
    if how == "--db":
        argv += ["--db", urls["bob"]]
    else:
        monkeypatch.setenv("FAPREVIEW_DB", urls["bob"])
    window = _make_window(build_parser().parse_args(argv), (lexicon, library), None, errors)
    try:
        assert window.isVisible() and window.store_status.connecting == urls["bob"]
        qtbot.waitUntil(lambda: window.controller.store is not None, timeout=10000)
        assert window.controller.reviewer == "bob" and "reviewer" not in window.dialogs
        assert window.windowTitle() == f"fapreview review — bob — {urls['bob']}"
    finally:
        window.close()
        window.controller.close()
