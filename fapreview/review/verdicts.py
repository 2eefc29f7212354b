"""The append-only verdict log: recording a verdict, undoing one, and proving that the tallies the
trigger of ``migrations/0003`` keeps still equal a recount of the log.

Recording or undoing adds a row (see ``migrations/0001_initial.sql``); a reviewer's current
verdict on a target is the latest row of that reviewer on it. Every row carries a UUID its client
made (``migrations/0004``): a verdict sent again with the same UUID, because the connection was
lost before the first attempt was acknowledged, finds its stored row instead of adding one.
"""

from __future__ import annotations

import re
import uuid as uuids
from typing import Any, cast

from ..core.errors import UnknownTargetError
from ..core.review_terms import MAX_SECONDS, VERDICTS, Target, Verdict
from .db import utc_now
from .engine.base import Tx
from .errors import StoreError
from .queries import HISTORY_SQL, verdict_row
from .records import VerdictRow

_NAME = re.compile(r"^[^\x00-\x1f\x7f]{1,64}$")


def check_name(name: str) -> str:
    """A reviewer's name as stored (trimmed), or a clear refusal."""
    clean = (name or "").strip()
    if not _NAME.match(clean):
        raise StoreError(f"reviewer name {name!r} must be 1-64 printable characters")
    return clean


def stored_name(tx: Tx, name: str) -> str | None:
    """The reviewer ``name`` (checked) as the database holds it, None for a new name: names are
    compared without case, so a name that differs only by case from a stored one is that
    reviewer. A database of an earlier fapreview may hold two names that differ only by case (both
    stay readable, and ``db check`` notes them): each is then reached by its exact spelling
    only."""
    if tx.execute("SELECT 1 FROM reviewers WHERE name = ?", (name,)).fetchone():
        return name
    folded = name.casefold()
    same = sorted(n for (n,) in tx.rows("SELECT name FROM reviewers") if n.casefold() == folded)
    if len(same) > 1:
        raise StoreError(f"the reviewer name {name!r} matches {len(same)} stored reviewers that "
                         f"differ only by case ({', '.join(same)}); give one of them exactly")
    return same[0] if same else None


def case_notes(tx: Tx) -> list[str]:
    """Reviewers whose names differ only by case (stored by an earlier fapreview)."""
    groups: dict[str, list[str]] = {}
    for (n,) in tx.rows("SELECT name FROM reviewers"):
        groups.setdefault(n.casefold(), []).append(n)
    return [f"the reviewers {' and '.join(sorted(names))} differ only by case (stored before "
            "names were compared without case): both stay as they are, each reached by its exact "
            "spelling only" for names in sorted(groups.values()) if len(names) > 1]


def check_verdict(verdict: str, seconds: float | None, comment: str | None = None) -> None:
    if verdict not in VERDICTS:
        raise StoreError(f"unknown verdict {verdict!r}; use approve, reject or skip")
    if seconds is not None and (isinstance(seconds, bool) or not isinstance(seconds, (int, float))
                                or not 0 <= seconds <= MAX_SECONDS):
        raise StoreError(f"the time spent must be 0 seconds or more and at most a day "
                         f"({MAX_SECONDS:g} s), not {seconds!r}")
    if comment is not None and "\x00" in comment:
        raise StoreError("a comment cannot hold a NUL character")


def check_uuid(value: str | uuids.UUID | None) -> str:
    """The verdict's client-made id in its canonical text form (a new one for None)."""
    if value is None:
        return str(uuids.uuid4())
    try:
        return str(value if isinstance(value, uuids.UUID) else uuids.UUID(str(value)))
    except ValueError:
        raise StoreError(f"{value!r} is not a UUID; make one per verdict with uuid.uuid4()") from None


def reviewer_id(tx: Tx, name: str) -> int:
    """The reviewer's row id, registering a new reviewer on first use."""
    row = tx.execute("SELECT id FROM reviewers WHERE name = ?", (name,)).fetchone()
    if row:
        return int(row[0])
    tx.execute("INSERT INTO reviewers (name, created) VALUES (?, ?) ON CONFLICT (name) DO NOTHING",
               (name, utc_now()))
    return int(tx.execute("SELECT id FROM reviewers WHERE name = ?", (name,)).fetchone()[0])


def resolve(tx: Tx, target: Target) -> int | None:
    """The sample's row id (None for a candidate target), after checking the target exists."""
    if tx.execute("SELECT 1 FROM candidates WHERE id = ?", (target.candidate_id,)).fetchone() is None:
        raise UnknownTargetError(f"there is no candidate {target.candidate_id} in {tx.location}")
    if target.sample_index is None:
        return None
    row = tx.execute("SELECT id FROM samples WHERE candidate_id = ? AND idx = ?",
                     (target.candidate_id, target.sample_index)).fetchone()
    if row is None:
        count = tx.execute("SELECT count(*) FROM samples WHERE candidate_id = ?",
                           (target.candidate_id,)).fetchone()[0]
        raise no_sample(target, int(count))
    return int(row[0])


def no_sample(target: Target, count: int) -> UnknownTargetError:
    """The one message for a sample target its candidate does not have (of ``count``), in
    people's numbering (samples from 1), as the command line takes them."""
    cid = target.candidate_id
    return UnknownTargetError(
        f"candidate {cid} has no sample {target.number} "
        f"(it has {count}: {Target(cid, 0)}..{Target(cid, count - 1)})"
        if count else f"candidate {cid} has no samples")


def _latest(tx: Tx, reviewer: int, candidate_id: int,
            sample_id: int | None) -> tuple[int, str | None] | None:
    row: tuple[int, str | None] | None = tx.execute(
        "SELECT verdict_id, verdict FROM current_verdicts WHERE candidate_id = ? AND sample_id = ?"
        " AND reviewer_id = ?",
        (candidate_id, sample_id or 0, reviewer),
    ).fetchone()
    return row


# One statement, so that a verdict on a server costs one round trip (Engine.write_one): the
# reviewer, the target and the verdict it supersedes are looked up by the INSERT itself. No row
# comes back when the UUID is already stored, the reviewer is new or the target does not exist;
# record() then finds out which, in a transaction.
RECORD_SQL = (
    "INSERT INTO verdicts (reviewer_id, candidate_id, sample_id, action, verdict, comment, seconds,"
    " created, supersedes, uuid)"
    " SELECT r.id, c.id, s.id, 'verdict', ?, CAST(? AS TEXT), CAST(? AS DOUBLE PRECISION), ?,"
    " cv.verdict_id, ?"
    " FROM reviewers r JOIN candidates c ON c.id = ?"
    " LEFT JOIN samples s ON s.candidate_id = c.id AND s.idx = ?"
    " LEFT JOIN current_verdicts cv ON cv.candidate_id = c.id AND cv.sample_id = coalesce(s.id, 0)"
    " AND cv.reviewer_id = r.id"
    " WHERE r.name = ? AND (s.id IS NOT NULL OR ? = 0)"
    " ON CONFLICT (uuid) DO NOTHING RETURNING id, supersedes"
)


def record_args(name: str, target: Target, verdict: Verdict, comment: str | None,
                seconds: float | None, uid: str) -> tuple[Any, ...]:
    """The parameters of :data:`RECORD_SQL` (its time is taken now)."""
    return (verdict, comment, seconds, utc_now(), uid, target.candidate_id, target.sample_index,
            name, int(target.is_sample))


def recorded(args: tuple[Any, ...], row: tuple[Any, ...]) -> VerdictRow:
    """The row :data:`RECORD_SQL` stored, from its parameters and what it returned."""
    verdict, comment, seconds, created, uid, candidate_id, index, name, _ = args
    return VerdictRow(int(row[0]), name, Target(candidate_id, index), "verdict", verdict, comment,
                      seconds, created, row[1], None, uid)


def record(tx: Tx, args: tuple[Any, ...]) -> VerdictRow:
    """Append a verdict (:func:`record_args`): it supersedes the reviewer's current one on the
    target, if any. A UUID already stored gives back its row (the same verdict sent again)."""
    row = tx.execute(RECORD_SQL, args).fetchone()
    if row is not None:
        return recorded(args, row)
    verdict, _, _, _, uid, candidate_id, index, name, _ = args
    target = Target(candidate_id, index)
    stored = stored_row(tx, uid, name, target, "verdict", verdict)
    if stored is not None:
        return stored
    reviewer_id(tx, name)
    resolve(tx, target)
    row = tx.execute(RECORD_SQL, args).fetchone()
    if row is None:  # the same UUID was stored by another connection meanwhile
        stored = stored_row(tx, uid, name, target, "verdict", verdict)
        if stored is None:  # by another reviewer, whose row this reader may not see
            raise StoreError(f"the verdict id {uid} is already used; make a new UUID for every "
                             "verdict")
        return stored
    return recorded(args, row)


def stored_row(tx: Tx, uid: str, name: str, target: Target | None, action: str,
               verdict: str | None) -> VerdictRow | None:
    """The row stored under ``uid``, if any, after checking it is the act being sent again."""
    found = tx.execute(HISTORY_SQL + " WHERE v.uuid = ?", (uid,)).fetchone()
    if found is None:
        return None
    row = verdict_row(found)
    if (row.reviewer, row.action) != (name, action) or (
            target is not None and (row.target, row.verdict) != (target, verdict)):
        raise StoreError(f"the verdict id {uid} is already used by verdict #{row.id} ({row.reviewer} "
                         f"{row.action} on {row.target}); make a new UUID for every verdict")
    return row


#: The reviewer's (the parameter's) latest verdict that is not undone yet: what an undo undoes.
_UNDOABLE_SQL = (
    "SELECT v.id, v.candidate_id, v.sample_id FROM verdicts v"
    " WHERE v.reviewer_id = ? AND v.action = 'verdict'"
    " AND NOT EXISTS (SELECT 1 FROM verdicts u WHERE u.undoes = v.id)"
    " ORDER BY v.id DESC LIMIT 1"
)


def next_undo(tx: Tx, name: str) -> VerdictRow | None:
    """The verdict of ``name`` that :func:`undo` would undo now, or None: nothing is left."""
    row = tx.execute("SELECT id FROM reviewers WHERE name = ?", (name,)).fetchone()
    last = None if row is None else tx.execute(_UNDOABLE_SQL, (row[0],)).fetchone()
    if last is None:
        return None
    return verdict_row(tx.execute(HISTORY_SQL + " WHERE v.id = ?", (last[0],)).fetchone())


def undo(tx: Tx, name: str, uid: str) -> VerdictRow | None:
    """Undo ``name``'s latest verdict that is not undone yet, by appending a row that restores
    what it replaced; None if nothing is left to undo. An undo sent again (same ``uid``) gives back
    the row the first one stored."""
    stored = stored_row(tx, uid, name, None, "undo", None)
    if stored is not None:
        return stored
    row = tx.execute("SELECT id FROM reviewers WHERE name = ?", (name,)).fetchone()
    if row is None:
        return None
    who = row[0]
    last = tx.execute(_UNDOABLE_SQL, (who,)).fetchone()
    if last is None:
        return None
    undone_id, candidate_id, sample_id = last
    restored = _before(tx, who, candidate_id, sample_id, undone_id)
    current = _latest(tx, who, candidate_id, sample_id)
    supersedes = current[0] if current else None
    created = utc_now()
    new_id = tx.insert(
        "INSERT INTO verdicts (reviewer_id, candidate_id, sample_id, action, verdict,"
        " created, supersedes, undoes, uuid) VALUES (?, ?, ?, 'undo', ?, ?, ?, ?, ?)",
        (who, candidate_id, sample_id, restored, created, supersedes, undone_id, uid),
    )
    index = None if sample_id is None else int(
        tx.execute("SELECT idx FROM samples WHERE id = ?", (sample_id,)).fetchone()[0])
    return VerdictRow(new_id, name, Target(candidate_id, index), "undo", restored,
                      None, None, created, supersedes, undone_id, uid)


def _before(tx: Tx, who: int, candidate_id: int, sample_id: int | None, undone_id: int) -> Verdict | None:
    """The reviewer's verdict on the target just before row ``undone_id`` (None: none)."""
    same_sample = "sample_id IS NULL" if sample_id is None else "sample_id = ?"
    args: tuple[Any, ...] = (who, candidate_id) + (() if sample_id is None else (sample_id,))
    before = tx.execute(
        f"SELECT verdict FROM verdicts WHERE reviewer_id = ? AND candidate_id = ? AND {same_sample}"
        " AND id < ? ORDER BY id DESC LIMIT 1", args + (undone_id,)).fetchone()
    return cast(Verdict, before[0]) if before else None


# The tallies are kept by the trigger of migrations/0003 (sample_id 0 = the candidate itself);
# _RECOUNT_SQL derives the same numbers from the verdict log alone: the latest row of each
# reviewer on each target, counted.
_RECOUNT_SQL = (
    "SELECT v.candidate_id, coalesce(v.sample_id, 0) AS target,"
    " sum(CASE WHEN v.verdict = 'approve' THEN 1 ELSE 0 END),"
    " sum(CASE WHEN v.verdict = 'reject' THEN 1 ELSE 0 END),"
    " sum(CASE WHEN v.verdict = 'skip' THEN 1 ELSE 0 END)"
    " FROM verdicts v JOIN (SELECT max(id) AS id FROM verdicts"
    "  GROUP BY candidate_id, coalesce(sample_id, 0), reviewer_id) AS latest ON latest.id = v.id"
    " GROUP BY v.candidate_id, coalesce(v.sample_id, 0)"
)


def derived_problems(tx: Tx) -> list[str]:
    """Where the tallies and current verdicts kept by the trigger differ from the verdict log."""
    kept = {(c, s): (a, r, k) for c, s, a, r, k in tx.rows(
        "SELECT candidate_id, sample_id, approvals, rejections, skips FROM tallies")}
    recount = {(c, s): (a, r, k) for c, s, a, r, k in tx.rows(_RECOUNT_SQL)}
    problems = []
    for key in sorted(set(kept) | set(recount)):
        if kept.get(key, (0, 0, 0)) != recount.get(key, (0, 0, 0)):
            target = Target(key[0]) if key[1] == 0 else f"sample row {key[1]} of {key[0]}"
            problems.append(f"the tally of {target} is {kept.get(key)} but the verdict log gives "
                            f"{recount.get(key)}")
    stale = tx.execute(
        "SELECT count(*) FROM current_verdicts c WHERE c.verdict_id != (SELECT max(id) FROM verdicts v"
        " WHERE v.candidate_id = c.candidate_id AND coalesce(v.sample_id, 0) = c.sample_id"
        " AND v.reviewer_id = c.reviewer_id)").fetchone()[0]
    if stale:
        problems.append(f"{stale} current verdicts are not the latest row of the log")
    return problems
