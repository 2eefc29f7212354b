"""Run by test_study_kill.py: the real study window (no renderer) of reviewer kim in study 1.
``answer``: answers three faces with the keyboard, says so after each (once it is stored), then
keeps running until it is killed. ``resume``: says which face is on screen, and quits."""

import sys

from PySide6.QtCore import Qt, QTimer
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.model.study_session import StudySession
from fapreview.app.widgets.errors import ErrorChannel
from fapreview.app.widgets.study_mode import StudyWindow

app = QApplication([])
store = StoreAdapter.open(sys.argv[1])
session = StudySession(store.studies(), 1, "kim")
window = StudyWindow(session, None, ErrorChannel())
window.show()
window.activateWindow()
QTest.qWaitForWindowActive(window)


def answer() -> None:
    for _ in range(3):
        assert session.trial is not None
        number = session.trial.number
        for key in (Qt.Key.Key_1, Qt.Key.Key_3, Qt.Key.Key_4):  # label 1, intensity 3, confidence 4
            QTest.keyClick(window, key)
        print(f"answered {number}", flush=True)


def resume() -> None:
    assert session.trial is not None
    print(f"on screen {session.trial.number}: {session.progress()[2]}", flush=True)
    app.quit()


QTimer.singleShot(0, answer if sys.argv[2] == "answer" else resume)
app.exec()
