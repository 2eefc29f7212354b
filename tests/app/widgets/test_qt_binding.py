"""The Qt binding itself: PySide6 6.12.0 on CPython 3.11 took a reference from None at every
void Qt call, so a long review session (tens of thousands of calls: a list of 10,000 candidates)
aborted the interpreter with "none_dealloc". The lock pins a release without that fault."""

from __future__ import annotations

import subprocess
import sys

CODE = """
import sys
from PySide6.QtWidgets import QApplication, QLabel
app = QApplication([])
label = QLabel()
before = sys.getrefcount(None)
for _ in range(20000):
    label.setText("x")
print(before - sys.getrefcount(None))
"""


def test_void_qt_calls_leave_none_alone():
    out = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True, timeout=120,
                         env={"QT_QPA_PLATFORM": "offscreen", "PATH": "/usr/bin:/bin"})
    assert out.returncode == 0, out.stderr[-500:]
    assert abs(int(out.stdout.strip())) < 100  # a few references come and go; 20,000 did not
