"""The append-only verdict log: recording a verdict, undoing one, and proving that the tallies the
trigger of ``migrations/0003`` keeps still equal a recount of the log.

Recording or undoing adds a row (see ``migrations/0001_initial.sql``); a reviewer's current
verdict on a target is the latest row of that reviewer on it.
"""

from __future__ import annotations

import re
import sqlite3
from pathlib import Path

from .db import utc_now
from .errors import StoreError, UnknownTargetError
from .records import VERDICTS, Target, Verdict, VerdictRow

_NAME = re.compile(r"^[^\x00-\x1f\x7f]{1,64}$")


def check_name(name: str) -> str:
    """A reviewer's name as stored (trimmed), or a clear refusal."""
    clean = (name or "").strip()
    if not _NAME.match(clean):
        raise StoreError(f"reviewer name {name!r} must be 1-64 printable characters")
    return clean


def check_verdict(verdict: str, seconds: float | None) -> None:
    if verdict not in VERDICTS:
        raise StoreError(f"unknown verdict {verdict!r}; use approve, reject or skip")
    if seconds is not None and not (seconds >= 0):
        raise StoreError(f"time spent must be 0 seconds or more, not {seconds}")


def reviewer_id(conn: sqlite3.Connection, name: str) -> int:
    """The reviewer's row id, registering a new reviewer on first use."""
    row = conn.execute("SELECT id FROM reviewers WHERE name = ?", (name,)).fetchone()
    if row:
        return int(row[0])
    cur = conn.execute("INSERT INTO reviewers (name, created) VALUES (?, ?)", (name, utc_now()))
    return int(cur.lastrowid or 0)


def resolve(conn: sqlite3.Connection, target: Target, path: Path) -> int | None:
    """The sample's row id (None for a candidate target), after checking the target exists."""
    if conn.execute("SELECT 1 FROM candidates WHERE id = ?", (target.candidate_id,)).fetchone() is None:
        raise UnknownTargetError(f"there is no candidate {target.candidate_id} in {path}")
    if target.sample_index is None:
        return None
    row = conn.execute("SELECT id FROM samples WHERE candidate_id = ? AND idx = ?",
                       (target.candidate_id, target.sample_index)).fetchone()
    if row is None:
        count = conn.execute("SELECT count(*) FROM samples WHERE candidate_id = ?",
                             (target.candidate_id,)).fetchone()[0]
        raise UnknownTargetError(
            f"candidate {target.candidate_id} has no sample {target.sample_index} "
            f"(it has {count}: {target.candidate_id}/0..{target.candidate_id}/{max(count - 1, 0)})"
            if count else f"candidate {target.candidate_id} has no samples"
        )
    return int(row[0])


def _latest(conn: sqlite3.Connection, reviewer: int, candidate_id: int,
            sample_id: int | None) -> tuple[int, str | None] | None:
    return conn.execute(
        "SELECT verdict_id, verdict FROM current_verdicts WHERE candidate_id = ? AND sample_id = ?"
        " AND reviewer_id = ?",
        (candidate_id, sample_id or 0, reviewer),
    ).fetchone()


def record(conn: sqlite3.Connection, name: str, target: Target, verdict: Verdict,
           comment: str | None, seconds: float | None, path: Path) -> VerdictRow:
    """Append ``name``'s verdict on ``target``; it supersedes their current one, if any."""
    who = reviewer_id(conn, name)
    sample_id = resolve(conn, target, path)
    previous = _latest(conn, who, target.candidate_id, sample_id)
    supersedes = previous[0] if previous else None
    created = utc_now()
    cur = conn.execute(
        "INSERT INTO verdicts (reviewer_id, candidate_id, sample_id, action, verdict, comment,"
        " seconds, created, supersedes) VALUES (?, ?, ?, 'verdict', ?, ?, ?, ?, ?)",
        (who, target.candidate_id, sample_id, verdict, comment, seconds, created, supersedes),
    )
    return VerdictRow(int(cur.lastrowid or 0), name, target, "verdict", verdict, comment,
                      seconds, created, supersedes, None)


def undo(conn: sqlite3.Connection, name: str) -> VerdictRow | None:
    """Undo ``name``'s latest verdict that is not undone yet, by appending a row that restores
    what it replaced; None if nothing is left to undo."""
    row = conn.execute("SELECT id FROM reviewers WHERE name = ?", (name,)).fetchone()
    if row is None:
        return None
    who = row[0]
    last = conn.execute(
        "SELECT v.id, v.candidate_id, v.sample_id FROM verdicts v"
        " WHERE v.reviewer_id = ? AND v.action = 'verdict'"
        " AND NOT EXISTS (SELECT 1 FROM verdicts u WHERE u.undoes = v.id)"
        " ORDER BY v.id DESC LIMIT 1",
        (who,),
    ).fetchone()
    if last is None:
        return None
    undone_id, candidate_id, sample_id = last
    before = conn.execute(
        "SELECT verdict FROM verdicts WHERE reviewer_id = ? AND candidate_id = ?"
        " AND sample_id IS ? AND id < ? ORDER BY id DESC LIMIT 1",
        (who, candidate_id, sample_id, undone_id),
    ).fetchone()
    restored = before[0] if before else None
    current = _latest(conn, who, candidate_id, sample_id)
    supersedes = current[0] if current else None
    created = utc_now()
    cur = conn.execute(
        "INSERT INTO verdicts (reviewer_id, candidate_id, sample_id, action, verdict,"
        " created, supersedes, undoes) VALUES (?, ?, ?, 'undo', ?, ?, ?, ?)",
        (who, candidate_id, sample_id, restored, created, supersedes, undone_id),
    )
    index = None if sample_id is None else int(
        conn.execute("SELECT idx FROM samples WHERE id = ?", (sample_id,)).fetchone()[0])
    return VerdictRow(int(cur.lastrowid or 0), name, Target(candidate_id, index), "undo", restored,
                      None, None, created, supersedes, undone_id)


# The tallies are kept by the trigger of migrations/0003 (sample_id 0 = the candidate itself);
# _RECOUNT_SQL derives the same numbers from the verdict log alone. SQLite takes the bare
# `verdict` column from the max(id) row of each group.
_RECOUNT_SQL = (
    "SELECT candidate_id, sample_id, sum(verdict IS 'approve'), sum(verdict IS 'reject'),"
    " sum(verdict IS 'skip') FROM ("
    "  SELECT candidate_id, coalesce(sample_id, 0) AS sample_id, verdict, max(id) FROM verdicts"
    "  GROUP BY candidate_id, coalesce(sample_id, 0), reviewer_id"
    ") GROUP BY candidate_id, sample_id"
)


def derived_problems(conn: sqlite3.Connection) -> list[str]:
    """Where the tallies and current verdicts kept by the trigger differ from the verdict log."""
    kept = {(c, s): (a, r, k) for c, s, a, r, k in conn.execute(
        "SELECT candidate_id, sample_id, approvals, rejections, skips FROM tallies")}
    recount = {(c, s): (a, r, k) for c, s, a, r, k in conn.execute(_RECOUNT_SQL)}
    problems = []
    for key in sorted(set(kept) | set(recount)):
        if kept.get(key, (0, 0, 0)) != recount.get(key, (0, 0, 0)):
            target = Target(key[0]) if key[1] == 0 else f"sample row {key[1]} of {key[0]}"
            problems.append(f"the tally of {target} is {kept.get(key)} but the verdict log gives "
                            f"{recount.get(key)}")
    stale = conn.execute(
        "SELECT count(*) FROM current_verdicts c WHERE c.verdict_id != (SELECT max(id) FROM verdicts v"
        " WHERE v.candidate_id = c.candidate_id AND coalesce(v.sample_id, 0) = c.sample_id"
        " AND v.reviewer_id = c.reviewer_id)").fetchone()[0]
    if stale:
        problems.append(f"{stale} current verdicts are not the latest row of the log")
    return problems
