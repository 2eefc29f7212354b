"""What is damaged in an SQLite file, said so that someone can act on it: the lines of SQLite's
``integrity_check`` up to where it gives up on a damaged page, which tables can no longer be read
whole, and what to do (restore a backup, or save what can still be read).

Python's ``sqlite3`` raises "database disk image is malformed" in the middle of
``integrity_check`` and of any scan that reaches a damaged page, so every query here is read row
by row and stops at the first error, keeping what came before it.
"""

from __future__ import annotations

import sqlite3
from pathlib import Path
from typing import Any
from urllib.request import pathname2url


def rows_until_error(conn: sqlite3.Connection, sql: str) -> tuple[list[tuple[Any, ...]], str | None]:
    """The rows of ``sql`` until SQLite fails, and why it failed (None: it did not)."""
    out: list[tuple[Any, ...]] = []
    try:
        cursor = conn.execute(sql)
        while True:
            row = cursor.fetchone()
            if row is None:
                return out, None
            out.append(row)
    except sqlite3.DatabaseError as err:
        return out, str(err)


def tables(conn: sqlite3.Connection) -> list[str]:
    """The file's own tables, as its schema lists them (read until it fails): every table a
    migration made, so that no list kept by hand falls behind the migrations."""
    rows, _ = rows_until_error(conn, "SELECT name FROM sqlite_master WHERE type = 'table'"
                                     " AND name NOT LIKE 'sqlite_%' ORDER BY rowid")
    return [r[0] for r in rows]


def damage(conn: sqlite3.Connection) -> tuple[list[str], list[str]]:
    """(problems, damaged tables) of the database behind ``conn``; both empty when healthy."""
    lines, stopped = rows_until_error(conn, "PRAGMA integrity_check")
    problems = [] if [r[0] for r in lines] == ["ok"] and stopped is None else \
        [str(r[0]) for r in lines]
    if stopped is not None:
        problems.append(f"integrity_check stopped at a damaged page: {stopped}")
    damaged = []
    if problems:
        for table in tables(conn):
            _, why = rows_until_error(conn, f'SELECT * FROM "{table}"')
            if why is not None:
                damaged.append(table)
    keys, why = rows_until_error(conn, "PRAGMA foreign_key_check")
    problems += [f"{table} row {rowid} points to a missing {parent} row"
                 for table, rowid, parent, _ in keys]
    if why is not None:
        problems.append(f"foreign_key_check stopped at a damaged page: {why}")
    return problems, damaged


def file_damage(path: Path) -> tuple[list[str], list[str]]:
    """:func:`damage` of a file that the store could not even open (its schema is damaged),
    through a read-only connection that changes nothing. When SQLite cannot open it at all, no
    table is named: none could be read to know which the file holds."""
    try:
        conn = sqlite3.connect("file:" + pathname2url(str(path.resolve())) + "?mode=ro", uri=True)
    except sqlite3.Error as err:
        return [f"SQLite cannot open it: {err}"], []
    try:
        return damage(conn)
    finally:
        conn.close()


def advice(path: str) -> str:
    """What to do about a damaged file, in one line."""
    return (f"restore {path} from a backup (`fapreview db backup` makes them); without one, "
            f"`fapreview db copy --salvage {path} NEW.sqlite3` copies what can still be read "
            "into a new file")
