"""Two windows on one database (two experts on one machine, or one expert with two windows):
both work, neither sees "database is locked", each notices what the other stored."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QMessageBox

from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.widgets.window import SYNC_INTERVAL_MS
from fapreview.core.generate import Options, Request


def key(qtbot, window, k) -> None:
    qtbot.keyClick(window.face, k)


def test_two_windows_share_one_database(qtbot, make_window, db_path, render, errors):
    first, second = StoreAdapter.open(db_path), StoreAdapter.open(db_path)
    try:
        ann = make_window(first, render, reviewer="ann")
        bob = make_window(second, render, reviewer="bob")
        assert bob.controller.items == []

        ann.controller.generate(Request(term="depressed", options=Options(samples=2)))
        assert len(ann.controller.items) == 4
        # the lead's view (she stored the first request: she leads the review), in which Bob's
        # verdict shows before Ann judges (otherwise it stays hidden: test_blind_window.py)
        ann.toggle_lead_view(True)
        ann.panel.question.button(QMessageBox.StandardButton.Yes).click()

        # Bob's window notices Ann's candidates by itself (its sync timer), without a restart.
        qtbot.waitUntil(lambda: len(bob.controller.items) == 4, timeout=4 * SYNC_INTERVAL_MS)
        target = bob.controller.targets[0]
        bob.controller.go_to(target)
        bob.activateWindow()
        qtbot.waitUntil(bob.isActiveWindow)
        key(qtbot, bob, Qt.Key.Key_A)
        assert bob.controller.status(target).mine == "approve"

        # Ann's window shows Bob's approval in the shared status, not as her own verdict.
        qtbot.waitUntil(lambda: ann.controller.status(target).status == "approved",
                        timeout=4 * SYNC_INTERVAL_MS)
        assert ann.controller.status(target).mine is None

        # Both judge the same sample at once; both verdicts are stored, no error reaches anyone.
        assert ann.controller.current_target == target
        ann.controller.judge("reject")
        bob.controller.go_to(target)
        bob.controller.judge("approve")
        assert errors.messages == []
        history = first.store.history()
        assert sorted(v.reviewer for v in history) == ["ann", "bob", "bob"]
    finally:
        first.close()
        second.close()
