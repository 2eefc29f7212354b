"""A guard against a reference-count bug of PySide6 6.12 (the lock's) on CPython 3.11.

Every call of a Qt method that returns nothing (``QPainter.setPen``, ``QTimer.stop``...) gives
back None without taking a reference to it, so each call takes one of None's references away.
CPython 3.12 and later never count None's references (it is immortal there); 3.11 does, and
aborts with "Fatal Python error: none_dealloc: deallocating None" once the count reaches zero:
after some tens of thousands of such calls, which is minutes of work for the app (one paint of
the wheel makes about sixty of them, the player twenty-five paints a second). The benchmarks'
occasional aborts ("none_dealloc", in ``tools/bench_app.py``) were this.

Until the app runs on CPython 3.12 or the lock holds a PySide6 without the bug, the widgets give
None 2**40 more references, once, when they are imported (:func:`keep_none_alive`). None is a
static object that is never freed, so a count that high changes nothing but keeps the bug from
ever reaching zero (it would take 2**40 calls).
"""

from __future__ import annotations

import ctypes
import sys

#: References given to None: more than any session makes Qt calls.
EXTRA = 2**40


def keep_none_alive() -> bool:
    """Give None :data:`EXTRA` references on a CPython that counts them (before 3.12); True when
    it did. Safe to call again: it gives them once per process."""
    if sys.implementation.name != "cpython" or sys.version_info >= (3, 12):
        return False
    if sys.getrefcount(None) > EXTRA // 2:
        return False
    ctypes.c_ssize_t.from_address(id(None)).value += EXTRA
    return True
