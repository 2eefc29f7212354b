"""SQLite's errors in words a reviewer can act on: which file, what went wrong, what to do."""

from __future__ import annotations

import sqlite3
from pathlib import Path

from ..db import PATIENCE
from ..errors import (DamagedStoreError, NotAStoreError, ReadOnlyStoreError, StoreBusyError,
                      StoreError)

_BUSY = {5, 6}  # SQLITE_BUSY, SQLITE_LOCKED
_READONLY = 8
_CORRUPT = 11
_FULL = 13
_CANTOPEN = 14
_NOTADB = 26


def _code(err: sqlite3.Error) -> int:
    return (getattr(err, "sqlite_errorcode", 0) or 0) & 0xFF


def translate(err: sqlite3.Error, path: Path, doing: str = "using",
              patience: float = PATIENCE) -> StoreError:
    """Turn SQLite's terse error into a message a reviewer can act on."""
    code = _code(err)
    text = str(err)
    if code in _BUSY or "locked" in text:
        return StoreBusyError(
            f"{path} is busy: another fapreview has held it for more than {patience:g} s "
            f"while {doing} it; try again"
        )
    if code == _READONLY or "readonly" in text:
        return ReadOnlyStoreError(
            f"{path} is read-only (the file or its folder cannot be written); reading commands "
            f"still work, copy it somewhere writable to review"
        )
    if code == _NOTADB or "not a database" in text:
        return NotAStoreError(f"{path} is not a fapreview database ({text})")
    if code == _CORRUPT or "malformed" in text:
        return DamagedStoreError(
            f"{path} is damaged ({text}); `fapreview db check --db {path}` lists what is "
            "damaged and what to do"
        )
    if code == _FULL or "full" in text:
        return StoreError(f"{path}: the disk is full; nothing was recorded ({text})")
    if code == _CANTOPEN:
        return StoreError(f"{path}: cannot open the database ({text})")
    return StoreError(f"{path}: {doing} the database failed: {text}")


def is_busy(err: sqlite3.Error) -> bool:
    """Another connection holds the lock: worth waiting for, unlike every other error."""
    return _code(err) in _BUSY or "database is locked" in str(err)
