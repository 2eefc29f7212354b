"""An SQLite file looked at from outside SQLite: its header read before SQLite may touch it, whether
fapreview could write it and its companions, and how a finished file takes its name.

A file is inspected (magic bytes, size against the header's page count, application id, schema
version) *before* SQLite opens it, so that a foreign, truncated or newer file is refused with a
clear message and left byte-for-byte as it was.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from ...core.paths import output_problem
from ..errors import NotAStoreError, ReadOnlyStoreError, StoreError
from ..schema import LATEST_VERSION, too_new

#: ``PRAGMA application_id`` of every fapreview database ("FAPR"), so that another program's SQLite
#: file is recognised as such instead of being "migrated" into ours.
APPLICATION_ID = 0x46415052
SQLITE_MAGIC = b"SQLite format 3\x00"


@dataclass(frozen=True)
class FileHeader:
    """What the first 100 bytes of an SQLite file say, read without SQLite touching the file."""

    size: int
    page_size: int
    pages: int | None
    user_version: int


def inspect_file(path: Path, latest: int = LATEST_VERSION) -> FileHeader:
    """Refuse anything that is not a whole fapreview database, reading only the header.

    The header's schema version can lag behind a WAL that was never checkpointed, but versions only
    grow, so a header that is already newer than this code is conclusive; the connection checks
    again afterwards.
    """
    size, head = _head(path)
    page_size = int.from_bytes(head[16:18], "big")
    page_size = 65536 if page_size == 1 else page_size
    if page_size < 512 or page_size & (page_size - 1):
        raise NotAStoreError(f"{path} is damaged: its header gives an impossible page size")
    pages: int | None = int.from_bytes(head[28:32], "big")
    if head[24:28] != head[92:96] or not pages:
        pages = None  # the in-header size is stale; SQLite then trusts the file size
    if size % page_size or (pages is not None and size < pages * page_size):
        expected = f"{pages * page_size} bytes" if pages else f"a multiple of {page_size} bytes"
        raise NotAStoreError(
            f"{path} is truncated or damaged: it has {size} bytes where its header promises "
            f"{expected}; restore it from a backup (fapreview db backup makes one)"
        )
    app_id = int.from_bytes(head[68:72], "big")
    version = int.from_bytes(head[60:64], "big")
    if app_id != APPLICATION_ID:
        raise NotAStoreError(
            f"{path} is an SQLite database of another program, not a fapreview database "
            f"(application id {app_id:#x}); fapreview leaves it alone"
        )
    if version > latest:
        raise too_new(path, version)
    return FileHeader(size, page_size, pages, version)


def _head(path: Path) -> tuple[int, bytes]:
    """The file's size and its first 100 bytes, once they look like the start of an SQLite file."""
    try:
        size = path.stat().st_size
        with path.open("rb") as fh:
            head = fh.read(100)
    except IsADirectoryError:
        raise NotAStoreError(f"{path} is a folder, not a fapreview database") from None
    except PermissionError:
        raise ReadOnlyStoreError(f"{path}: permission denied; fapreview cannot even read it") from None
    if size == 0:
        raise NotAStoreError(
            f"{path} is an empty file, not a fapreview database "
            "(remove it, or pass another --db, to start a new one)"
        )
    if not head.startswith(SQLITE_MAGIC) and not (len(head) < 16 and SQLITE_MAGIC.startswith(head)):
        raise NotAStoreError(f"{path} is not a fapreview database (it is not an SQLite file)")
    if len(head) < 100:
        raise NotAStoreError(f"{path} is truncated: {size} bytes, shorter than an SQLite header")
    return size, head


def writable_reason(path: Path) -> str | None:
    """Why fapreview could not write ``path`` (None if it can): the file, its -wal/-shm companions
    and, when those do not exist yet, the folder that must hold them."""
    if not os.access(path, os.W_OK):
        return f"{path} is read-only"
    for suffix in ("-wal", "-shm"):
        side = path.with_name(path.name + suffix)
        if side.exists():
            if not os.access(side, os.W_OK):
                return f"{side} is read-only"
        elif not os.access(path.parent, os.W_OK | os.X_OK):
            return f"the folder {path.parent} is read-only (SQLite keeps {side.name} there)"
    return None


def require_writable(path: Path) -> None:
    reason = writable_reason(path)
    if reason:
        raise ReadOnlyStoreError(
            f"{reason}: fapreview needs to write to {path.name} for this; reading commands "
            "(review list, review show, export, db check) still work, or copy it somewhere writable"
        )


def check_new_file(target: Path, what: str) -> None:
    """Refuse, naming ``target`` itself, a new file (``what``: "the backup") that cannot be
    made where asked: its folder is missing, not a folder, or read-only. (It is written under a
    hidden temporary name beside the target, which no message should make anyone look for.)"""
    problem = output_problem(target)
    if problem is not None:
        raise StoreError(f"cannot write {what} {target}: it {problem}")
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.exists():
        raise StoreError(f"cannot write {what} {target}: the folder {folder} does not exist; "
                         "create it, or choose another place")
    if not folder.is_dir():
        raise StoreError(f"cannot write {what} {target}: {folder} is not a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ReadOnlyStoreError(f"cannot write {what} {target}: the folder {folder} is "
                                 "read-only; choose a folder you may write")


def place(tmp: Path, target: Path) -> None:
    """Give the finished file ``tmp`` its name ``target`` without ever replacing an existing file:
    a hard link fails if the name is taken; where links are not supported, rename after a check."""
    try:
        os.link(tmp, target)
    except FileExistsError:
        raise
    except OSError:
        if target.exists():
            raise FileExistsError(target) from None
        os.rename(tmp, target)


def remove_leftovers(tmp: Path) -> None:
    """A temporary database and the -wal and -shm files SQLite may have left beside it."""
    for leftover in (tmp, Path(f"{tmp}-wal"), Path(f"{tmp}-shm")):
        leftover.unlink(missing_ok=True)
