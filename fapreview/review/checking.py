"""``fapreview db check``: what is wrong with a review, found without failing on it.

A check runs on a database that may be damaged, so each part of it (the engine's integrity, the
tallies against the verdict log, the row counts, the reviewers) is run on its own: a part that a
damaged page stops becomes a problem in the report, and the rest is still checked.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from types import MappingProxyType
from typing import TypeVar

from . import verdicts
from .engine.base import Engine, Tx
from .errors import DamagedStoreError
from .records import CheckReport
from .schema import LATEST_VERSION

T = TypeVar("T")


#: Where a table's rows are counted: the trials through what every role may read of them (the
#: same rows; on a server a reviewer may not read the table itself, which holds the intended words).
_COUNTED = {"study_trials": "study_trials_seen"}

#: A further check of a part of the record: what it is called, and a read that lists its problems.
Check = tuple[str, Callable[[Tx], list[str]]]


def report(db: Engine, tables: tuple[str, ...], checks: tuple[Check, ...] = ()) -> CheckReport:
    """Integrity (SQLite: the file; a server: the append-only triggers and row-level security),
    foreign keys, the derived tallies against the log, each part's own ``checks`` (revisions
    against their candidates), schema version, row counts, and notes on what is odd but kept
    (reviewers whose names differ only by case)."""
    problems = db.integrity_problems()
    damaged = bool(problems)
    derived = _part(lambda: db.read(verdicts.derived_problems, doing="checking"),
                    "the tallies cannot be compared with the verdict log", problems)
    problems += derived or []
    for what, check in checks:
        found = _part(partial(db.read, check, doing="checking"), f"{what} cannot be checked",
                      problems)
        derived = (derived or []) + (found or [])
        problems += found or []
    counts = {}
    for table in tables:
        count = _part(partial(db.read, partial(_count, _COUNTED.get(table, table))),
                      f"the rows of {table} cannot be counted", problems)
        if count is not None:
            counts[table] = count
    notes = _part(lambda: db.read(verdicts.case_notes, doing="checking"),
                  "the reviewers cannot be read", problems) or []
    version = _part(lambda: db.schema_version, "the schema version cannot be read", problems)
    return CheckReport(db.location, -1 if version is None else version, LATEST_VERSION,
                       tuple(problems), MappingProxyType(counts), tuple(notes),
                       damaged or len(problems) > len(derived or []))


def _count(table: str, tx: Tx) -> int:
    return int(tx.execute(f"SELECT count(*) FROM {table}").fetchone()[0])


def _part(run: Callable[[], T], what: str, problems: list[str]) -> T | None:
    """``run()``, or None when a damaged file stops it (``what`` and why added to problems)."""
    try:
        return run()
    except DamagedStoreError as err:
        problems.append(f"{what}: {err.__cause__ or err}")
        return None
