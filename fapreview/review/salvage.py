"""What can still be read of a damaged SQLite review, copied into a new one (``fapreview db copy
--salvage DAMAGED NEW``), for when no backup exists.

Each table is read whole when it can be; a table that a damaged page stops is read row by row
(its ids, one lookup each), so that only the rows on the damaged pages are lost. Rows that point
to a lost row are dropped too (a sample of a lost candidate, a verdict on it), and a verdict that
superseded or undid a lost verdict keeps its own verdict with that link cleared. The new review is
written and checked as every copy is (its own check passes, it holds exactly the rows salvaged);
the report says, per table, how many rows were lost. The damaged file is only read.
"""

from __future__ import annotations

import os
import sqlite3
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any
from urllib.request import pathname2url

from ..core.paths import path_problem
from .copy import COLUMNS, CopyReport, copy_rows
from .engine.sqlite_check import rows_until_error
from .errors import StoreError
from .store import Store

#: How many missing ids in a row end the row-by-row search past the highest id known.
_GAP = 1000
@dataclass(frozen=True)
class SalvageReport:
    """A salvage copy: the copy's report, and per table the rows that could not be kept."""

    copy: CopyReport
    lost: dict[str, int]
    unlinked: int


def salvage_review(path: Path, target: str | os.PathLike[str]) -> SalvageReport:
    """Copy every row of the damaged file ``path`` that can be read, and whose references are
    whole, into the new or empty ``target``."""
    problem = path_problem(path)
    if problem is not None:
        raise StoreError(f"{path} {problem}; nothing can be salvaged from it")
    try:
        conn = sqlite3.connect("file:" + pathname2url(str(path.resolve())) + "?mode=ro", uri=True)
    except sqlite3.Error as err:
        raise StoreError(f"{path} cannot be opened at all ({err}); nothing can be salvaged") from None
    try:
        references = {table: _references(conn, table) for table in COLUMNS}
        found = {table: _readable(conn, table, columns, references)
                 for table, columns in COLUMNS.items()}
        known = {table: _known_count(conn, table) for table in COLUMNS}
    finally:
        conn.close()
    kept, unlinked = _whole(found, references)
    lost = {t: max(known[t], len(found[t])) - len(kept[t]) for t in COLUMNS}

    def verify(dest: Store, counts: dict[str, int]) -> CopyReport:
        checked = dest.check()
        if checked.problems or dict(checked.counts) != counts:
            raise StoreError(f"the salvaged copy in {dest.location} fails its check "
                             f"({(checked.problems or ('row counts differ',))[0]}); do not use it")
        return CopyReport(str(path), dest.location, MappingProxyType(counts), "")

    return SalvageReport(copy_rows(kept, target, verify), lost, unlinked)


def _references(conn: sqlite3.Connection, table: str) -> tuple[tuple[str, str], ...]:
    """(column, table it points to) of every reference of ``table`` that a salvaged row must keep
    whole, as the file's own schema declares them (so every migration's are there)."""
    rows, _ = rows_until_error(conn, f"PRAGMA foreign_key_list({table})")
    return tuple((r[3], r[2]) for r in reversed(rows))


def _readable(conn: sqlite3.Connection, table: str, columns: str,
              references: dict[str, tuple[tuple[str, str], ...]]) -> list[tuple[Any, ...]]:
    """Every row of ``table`` that can be read, in id order (study_panel, which has no id, by its
    first column, and without the search row by row, which needs ids)."""
    first = columns.split(",")[0].strip()
    rows, why = rows_until_error(conn, f"SELECT {columns} FROM {table} ORDER BY {first}")
    if why is None or first != "id":
        return rows
    out = {}
    for rowid in _ids(conn, table, {r[0] for r in rows}, references):
        row, fail = rows_until_error(conn, f"SELECT {columns} FROM {table} WHERE id = {rowid}")
        if fail is None and row:
            out[rowid] = row[0]
    return [out[i] for i in sorted(out)]


def _ids(conn: sqlite3.Connection, table: str, seen: set[int],
         references: dict[str, tuple[tuple[str, str], ...]]) -> Iterator[int]:
    """Ids to look up: 1 up to the highest known (from the table or from rows pointing to it),
    then on until :data:`_GAP` ids in a row are missing."""
    high = max(seen, default=0)
    for sql in (f"SELECT max(id) FROM {table}",
                *(f"SELECT max({col}) FROM {child}" for child, refs in references.items()
                  for col, parent in refs if parent == table)):
        got, _ = rows_until_error(conn, sql)
        if got and got[0][0] is not None:
            high = max(high, int(got[0][0]))
    rowid, misses = 0, 0
    while rowid < high or misses < _GAP:
        rowid += 1
        yield rowid
        exists, _ = rows_until_error(conn, f"SELECT 1 FROM {table} WHERE id = {rowid}")
        misses = 0 if exists else misses + 1


def _known_count(conn: sqlite3.Connection, table: str) -> int:
    """How many rows the table held, when SQLite can still count them (0 otherwise)."""
    got, _ = rows_until_error(conn, f"SELECT count(*) FROM {table}")
    return int(got[0][0]) if got else 0


def _whole(found: dict[str, list[tuple[Any, ...]]],
           references: dict[str, tuple[tuple[str, str], ...]]) -> tuple[dict[str, list[Any]], int]:
    """The rows whose references are all kept, and how many verdicts lost a link to a lost
    verdict (cleared). Dropping repeats until nothing more goes: references run both ways
    between candidates and the revisions that made them, and an answer may point to the answer
    it corrected. A verdict's links to other verdicts are :func:`_relink`'s."""
    kept = dict(found)
    while True:
        ids = {table: {r[0] for r in rows} for table, rows in kept.items()}
        before = sum(map(len, kept.values()))
        for table, columns in COLUMNS.items():
            names = [c.strip() for c in columns.split(",")]
            refs = [(names.index(col), parent) for col, parent in references[table]
                    if col in names and not (table == parent == "verdicts")]
            kept[table] = [r for r in kept[table]
                           if all(r[i] is None or r[i] in ids[parent] for i, parent in refs)]
        if sum(map(len, kept.values())) == before:
            break
    return kept, _relink(kept, {r[0] for r in kept["verdicts"]})


def _relink(kept: dict[str, list[Any]], verdict_ids: set[int]) -> int:
    """In id order: an undo of a lost verdict is lost too (an undo must name what it undid); a
    verdict that superseded a lost one keeps its verdict, the link cleared. How many cleared."""
    names = [c.strip() for c in COLUMNS["verdicts"].split(",")]
    supersedes, undoes = names.index("supersedes"), names.index("undoes")
    unlinked, out = 0, []
    for row in kept["verdicts"]:
        if row[undoes] is not None and row[undoes] not in verdict_ids:
            verdict_ids.discard(row[0])
            continue
        if row[supersedes] is not None and row[supersedes] not in verdict_ids:
            row = (*row[:supersedes], None, *row[supersedes + 1:])
            unlinked += 1
        out.append(row)
    kept["verdicts"] = out
    return unlinked
