"""Run by test_kill_revision.py: a real review window that saves three revisions through its
editor, saying so after each, then starts a fourth and stops inside its transaction (after the
revision's INSERT, before the COMMIT: the store's own code, slowed down here) until it is killed."""

import sys
import time

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication

import fapreview.review.revisions as revisions
from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.model.controller import ReviewController
from fapreview.app.widgets.errors import ErrorChannel
from fapreview.app.widgets.window import MainWindow
from fapreview.core.generate import Options, Request
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library

saves = {"n": 0}
stored_add = revisions.add


def add_then_wait(*args, **kwargs):
    row = stored_add(*args, **kwargs)
    if saves["n"] == 3:  # the fourth: its rows are written, the transaction is still open
        print(f"inside {row.id}", flush=True)
        time.sleep(60)
    return row


revisions.add = add_then_wait
app = QApplication([])
store = StoreAdapter.open(sys.argv[1])
controller = ReviewController(load_lexicon(), load_library(), store, "kim")
window = MainWindow(controller, None, ErrorChannel())
window.show()
controller.generate(Request(term="depressed", options=Options(samples=2)))


def save_four() -> None:
    for n in range(4):
        window.correct()  # E: the editor on the sample on screen (the latest revision's first)
        panel = window.editor
        assert panel.editor is not None
        lo, hi = panel.editor.ranges[19]
        panel.rows[19].slider.setValue((lo, hi + 10 + n))
        panel.reason.setText(f"lids, step {n}")
        panel.save()
        saves["n"] += 1
        assert controller.current_candidate is not None
        print(f"saved {controller.current_candidate.id}", flush=True)


QTimer.singleShot(0, save_four)
app.exec()
