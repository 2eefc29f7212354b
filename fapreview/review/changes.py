"""What changed in a review since a reader last looked, and the statuses of only that: a review
window of 10,000 candidates (50,000 targets) refreshes what one verdict touched, not everything.

A reader keeps a :class:`ChangeMark`: which candidate and verdict rows it has seen. Both tables
only grow (verdicts are append-only, candidates are never deleted), and every verdict names its
candidate, so the candidates whose status may have changed are those added since, and those named
by verdicts added since. Ids are not always committed in their order on a server (two clients'
transactions interleave), so a mark remembers every id it has seen among the newest
:data:`WINDOW` and looks again at that whole window each time: a row committed late, below ids
already seen, is still found (unless :data:`WINDOW` other rows were committed meanwhile, which
single-statement verdicts never come near).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from ..core.review_terms import Target, TargetStatus
from .engine.base import Tx
from .policy import Policy
from .queries import candidate_rows, statuses
from .records import CandidateRow

#: How many of the newest ids of a table a mark looks at again.
WINDOW = 1000


@dataclass(frozen=True)
class Seen:
    """The rows of one table a reader has seen: all up to ``high - WINDOW``, and ``recent``, the
    ids seen above that."""

    high: int = 0
    recent: frozenset[int] = frozenset()

    def new(self, ids: Sequence[int]) -> list[int]:
        """Of ``ids`` (every id above ``high - WINDOW``), those not seen yet."""
        return [i for i in ids if i not in self.recent and i > self.high - WINDOW]

    def then(self, ids: Sequence[int]) -> Seen:
        """What has been seen once ``ids`` (every id above ``high - WINDOW``) were read too."""
        high = max(self.high, max(ids, default=0))
        return Seen(high, frozenset(i for i in (*self.recent, *ids) if i > high - WINDOW))


@dataclass(frozen=True)
class ChangeMark:
    """Where a reader's view of the review stands (opaque to it: hand it back to
    :meth:`~fapreview.review.store.Store.statuses_since`)."""

    candidates: Seen = Seen()
    verdicts: Seen = Seen()
    reviewer: str | None = None
    policy: str = ""


@dataclass(frozen=True)
class StatusChanges:
    """What changed since a mark: the rows of the candidates added or judged since (all of them
    when there was no mark), the status of each of their targets for one reviewer, the sample
    seeds of the candidates added, and the mark to pass next time."""

    mark: ChangeMark
    rows: tuple[CandidateRow, ...]
    statuses: Mapping[Target, TargetStatus]
    added: tuple[int, ...]
    seeds: Mapping[int, tuple[int, ...]]
    #: The whole review (no mark was given, or it was for another reviewer or policy): what a
    #: reader holds is to be replaced, not updated.
    everything: bool = False


def since(tx: Tx, mark: ChangeMark | None, policy: Policy, reviewer: str | None) -> StatusChanges:
    """:class:`StatusChanges` since ``mark`` (None: everything), read in the caller's snapshot."""
    if mark is not None and (mark.reviewer, mark.policy) != (reviewer, policy.name):
        mark = None  # another reviewer's "mine" or another policy: nothing can be reused
    before = mark or ChangeMark()
    cand_ids = _ids_above(tx, "candidates", "id", before.candidates, mark is None)
    verdict_rows = _verdicts_above(tx, _floor(tx, "verdicts", before.verdicts, mark is None))
    verdict_ids = [v for v, _ in verdict_rows]
    added = before.candidates.new(cand_ids) if mark is not None else cand_ids
    new_verdicts = set(before.verdicts.new(verdict_ids))
    if mark is None:
        touched: list[int] | None = None
    else:
        touched = sorted(set(added) | {c for v, c in verdict_rows if v in new_verdicts})
    rows = candidate_rows(tx, policy, ids=touched)
    found = statuses(tx, policy, reviewer, ids=touched, rows=rows) if rows else {}
    after = ChangeMark(before.candidates.then(cand_ids), before.verdicts.then(verdict_ids),
                       reviewer, policy.name)
    added_ids = [r.id for r in rows] if mark is None else added
    return StatusChanges(after, tuple(rows), MappingProxyType(found), tuple(added_ids),
                         MappingProxyType(_seeds(tx, added_ids if mark is not None else None)),
                         mark is None)


def _verdicts_above(tx: Tx, floor: int) -> list[tuple[int, int]]:
    """(id, candidate id) of the verdicts above ``floor`` that the reader may see."""
    rows = tx.rows("SELECT v.id, v.candidate_id, v.sample_id, p.name FROM verdicts v"
                   " JOIN reviewers p ON p.id = v.reviewer_id WHERE v.id > ? ORDER BY v.id", (floor,))
    sight = tx.sight
    return [(v, c) for v, c, s, who in rows
            if sight is None or who == sight.name or sight.sees_target(c, s)]


def _floor(tx: Tx, table: str, seen: Seen, everything: bool) -> int:
    """The id above which rows are read: the window below the newest seen (for everything, the
    window below the table's newest, for the mark to start from)."""
    if everything:
        high = tx.execute(f"SELECT coalesce(max(id), 0) FROM {table}").fetchone()[0]
        return max(0, int(high) - WINDOW)
    return max(0, seen.high - WINDOW)


def _ids_above(tx: Tx, table: str, column: str, seen: Seen, everything: bool) -> list[int]:
    floor = 0 if everything else _floor(tx, table, seen, False)
    return [i for (i,) in tx.rows(f"SELECT {column} FROM {table} WHERE {column} > ? ORDER BY "
                                  f"{column}", (floor,))]


def _seeds(tx: Tx, ids: Sequence[int] | None) -> dict[int, tuple[int, ...]]:
    """Candidate id -> the seeds of its samples in index order (all candidates for None)."""
    if ids is not None and not ids:
        return {}
    where, args = tx.in_ids("candidate_id", ids)
    out: dict[int, list[Any]] = {}
    for cid, seed in tx.rows(f"SELECT candidate_id, seed FROM samples WHERE 1 = 1{where}"
                             " ORDER BY candidate_id, idx", args):
        out.setdefault(cid, []).append(seed)
    return {cid: tuple(seeds) for cid, seeds in out.items()}
