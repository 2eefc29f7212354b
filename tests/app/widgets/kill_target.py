"""Run by test_kill.py: a real review window that judges three samples with the keyboard, says
so after each, then keeps running until it is killed."""

import sys

from PySide6.QtCore import Qt, QTimer
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.model.controller import ReviewController
from fapreview.app.widgets.errors import ErrorChannel
from fapreview.app.widgets.window import MainWindow
from fapreview.core.generate import Options, Request
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library

app = QApplication([])
store = StoreAdapter.open(sys.argv[1])
controller = ReviewController(load_lexicon(), load_library(), store, "kim")
window = MainWindow(controller, None, ErrorChannel())
window.show()
window.activateWindow()
QTest.qWaitForWindowActive(window)  # window shortcuts need the active window
controller.generate(Request(term="depressed", options=Options(samples=2)))


def judge() -> None:
    for _ in range(3):
        target = controller.current_target
        assert target is not None
        QTest.keyClick(window.face, Qt.Key.Key_A)
        # What the window now shows as given (its list reads it back from the store).
        print(f"{controller.status(target).mine} {target[0]}/{target[1]}", flush=True)


QTimer.singleShot(0, judge)
app.exec()
