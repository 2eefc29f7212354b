"""The work-around for PySide6 6.12 on Python 3.11 (``fapreview.app.widgets.pyside_none``): Qt's
void methods take a reference from None each, so a list of 10,000 candidates aborted the
interpreter. With the widgets imported, 200,000 such calls are harmless; without, they still
abort (when that stops, the work-around can go)."""

from __future__ import annotations

import os
import subprocess
import sys

_CALLS = r"""
import sys
if sys.argv[1] == "widgets":
    import fapreview.app.widgets
from PySide6.QtWidgets import QApplication, QTreeWidgetItem
app = QApplication([])
item = QTreeWidgetItem(["x"])
for i in range(200_000):
    item.setText(0, "y")
print("done", flush=True)
"""


def _run(mode: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", _CALLS, mode], capture_output=True, text=True,
                          timeout=120, env={**os.environ, "QT_QPA_PLATFORM": "offscreen"})


def test_a_long_session_of_qt_calls_survives_with_the_widgets() -> None:
    done = _run("widgets")
    assert done.returncode == 0 and done.stdout == "done\n", done.stderr[-500:]


def test_the_pyside_bug_is_still_there_without_the_work_around() -> None:
    done = _run("bare")
    assert done.returncode != 0 and "deallocating None" in done.stderr
