"""A work-around for PySide6 6.12 on Python 3.11: every call of a Qt method that returns nothing
(``setText``, ``setData``, ...) takes one reference from ``None`` without having given it, as if
``None`` were immortal, which it is only from Python 3.12 on. ``None`` starts with a few thousand
references, so a window that fills a list of 10,000 candidates (50,000 rows) makes the
interpreter abort ("Fatal Python error: none_dealloc: deallocating None"), and so, sooner or
later, does any long session (and the benchmark's exit, ``tools/bench_app.py``).

Python 3.12 makes ``None`` immortal by giving it a reference count no program can exhaust; this
does the same on 3.11, once, when the widgets are imported. Remove it with a PySide6 that keeps
its references, or with Python 3.12.
"""

from __future__ import annotations

import ctypes
import sys

#: References given to None: more than any session takes (one per Qt call), less than half of
#: what a signed 64-bit count holds.
REFERENCES = 1 << 40


def make_none_immortal() -> None:
    """Give ``None`` :data:`REFERENCES` more references, on Pythons before 3.12, once."""
    if sys.version_info >= (3, 12) or sys.getrefcount(None) > REFERENCES:
        return
    count = ctypes.c_ssize_t.from_address(id(None))  # ob_refcnt, the object's first field
    count.value += REFERENCES
