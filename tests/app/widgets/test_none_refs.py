"""PySide6 6.12 takes a reference from None at every call of a Qt method that returns nothing; on
CPython 3.11 the process aborts ("none_dealloc") once None has none left. With the widgets
imported, a million such calls (what a long session makes) leave the process alive."""

from __future__ import annotations

import subprocess
import sys

CALLS = """
import os, sys
os.environ["QT_QPA_PLATFORM"] = "offscreen"
{guard}
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication
app = QApplication([])
timer = QTimer()
before = sys.getrefcount(None)
for _ in range(1000):
    timer.stop()
print(before - sys.getrefcount(None))
for _ in range(1_000_000):
    timer.stop()
print("alive")
"""


def run(guard: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", CALLS.format(guard=guard)], capture_output=True,
                          text=True, timeout=120)


def test_a_million_qt_calls_leave_the_app_alive() -> None:
    guarded = run("import fapreview.app.widgets")
    assert guarded.returncode == 0 and guarded.stdout.split()[-1] == "alive", guarded.stderr
    if sys.version_info < (3, 12):  # the bug is there: each call took a reference from None
        assert guarded.stdout.split()[0] == "1000"
        bare = run("")
        assert bare.returncode != 0 and "none_dealloc" in bare.stderr  # what the guard prevents
