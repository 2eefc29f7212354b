"""What one reader may see of a review: blinding, held by the store for the reviewer it reads as
(:meth:`Store.as_reviewer <fapreview.review.store.Store.as_reviewer>`), on both engines, with
the same rules as the server's own policies (``migrations/0007_panel_rules.sql``), which hold a
reviewer's role to them whatever program it connects with:

* a target's verdicts, comments, current verdicts and tally: the reader's own, and everybody's once
  the reader has judged it (the rule of :mod:`fapreview.core.blinding` over their current verdicts:
  a sample once they have a verdict on it or on its whole candidate, a candidate once they have one
  on it or on every one of its samples);
* a study's intended words and what its trials show (the candidate and sample, the source): once
  the reader has answered every trial blind; the other reviewers' answers (and the online
  raters'): once the reader has finished the study (every blind answer and every similarity in);
  both once the lead has closed the study (``migrations/*_online_raters.sql``), whose report is
  then everybody's.

A reader with no sight (None: a lead, a script on a file) sees everything. Each transaction the
store opens for a reader carries its :class:`Sight` as ``tx.sight``; the queries of
:mod:`.queries`, :mod:`.changes` and :mod:`.study.rows` consult it, reading the parts they need
(each part is read once per transaction, in its snapshot).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cached_property
from typing import TypeVar

from .engine.base import Engine, Rights, Tx
from .errors import StoreRightsError
from ..core.review_terms import Target

T = TypeVar("T")

# The targets the reviewer (the parameter, three times) has revealed, as (candidate, sample row or
# 0, sample index): the core's rule (fapreview.core.blinding) in the server's own SQL, the body of
# fapreview_revealed() in migrations/0007 (test_server_blinding.py checks all three agree).
_REVEALED_SQL = (
    "SELECT r.candidate_id, r.sample_id, s.idx FROM ("
    "SELECT m.candidate_id, m.sample_id FROM current_verdicts m"
    " WHERE m.reviewer_id = ? AND m.verdict IS NOT NULL"
    " UNION SELECT s.candidate_id, s.id FROM samples s JOIN current_verdicts m"
    " ON m.candidate_id = s.candidate_id AND m.sample_id = 0"
    " WHERE m.reviewer_id = ? AND m.verdict IS NOT NULL"
    " UNION SELECT m.candidate_id, 0 FROM current_verdicts m JOIN candidates c ON c.id = m.candidate_id"
    " WHERE m.reviewer_id = ? AND m.verdict IS NOT NULL AND m.sample_id != 0"
    " GROUP BY m.candidate_id, c.n_samples HAVING count(*) = c.n_samples) r"
    " LEFT JOIN samples s ON s.id = r.sample_id"
)
# The studies whose blind phase, and which as a whole, the reviewer (the parameter) has finished,
# and every closed study; the same as the server's fapreview_studies_unblinded() and
# fapreview_studies_finished() (the online raters' step, migrations/*_online_raters.sql, replaced
# 0007's).
_UNBLINDED_SQL = (
    "SELECT t.study_id FROM study_trials_seen t"
    " LEFT JOIN (SELECT DISTINCT trial_id FROM study_answers WHERE reviewer_id = ? AND phase = 'blind') a"
    " ON a.trial_id = t.id GROUP BY t.study_id HAVING count(*) = count(a.trial_id)"
    " UNION SELECT study_id FROM study_closures"
)
_FINISHED_SQL = (
    "SELECT t.study_id FROM study_trials_seen t GROUP BY t.study_id"
    " HAVING count(*) + sum(CASE WHEN t.kind = 'item' THEN 1 ELSE 0 END)"
    " = (SELECT count(*) FROM (SELECT DISTINCT a.trial_id, a.phase FROM study_answers a"
    " WHERE a.study_id = t.study_id AND a.reviewer_id = ?) d)"
    " UNION SELECT study_id FROM study_closures"
)


class Sight:
    """What the reviewer ``name`` (as stored) may see, read in the transaction ``tx``. ``held``:
    the server holds the connection to these very rules already (a reviewer's own role reading as
    itself), so the rows it returns need no second look."""

    def __init__(self, tx: Tx, name: str, held: bool = False) -> None:
        self._tx = tx
        self.name = name
        self.held = held

    @cached_property
    def reviewer_id(self) -> int | None:
        row = self._tx.execute("SELECT id FROM reviewers WHERE name = ?", (self.name,)).fetchone()
        return None if row is None else int(row[0])

    @cached_property
    def _revealed(self) -> tuple[frozenset[tuple[int, int | None]], frozenset[int], frozenset[int]]:
        """(targets as (candidate, sample index or None), their candidates' ids, their samples'
        row ids) the reviewer has revealed. Plain tuples: a :class:`Target` equals its tuple, and
        a listing of 10,000 candidates tests thousands of them."""
        if self.reviewer_id is None:
            return frozenset(), frozenset(), frozenset()
        found = self._tx.rows(_REVEALED_SQL, (self.reviewer_id,) * 3)
        return (frozenset((c, i if s else None) for c, s, i in found),
                frozenset(c for c, s, _ in found if not s), frozenset(s for _, s, _ in found if s))

    @property
    def targets(self) -> frozenset[Target]:
        """The targets whose status and others' verdicts the reviewer may see."""
        return frozenset(Target(c, i) for c, i in self._revealed[0])

    def sees_target(self, candidate_id: int, sample_row: int | None) -> bool:
        """Whether the tally of a candidate (``sample_row`` None or 0) or of the sample in row
        ``sample_row`` is the reviewer's to see."""
        if self.held:
            return True
        if not sample_row:
            return candidate_id in self._revealed[1]
        return sample_row in self._revealed[2]

    def sees_verdict(self, reviewer: str, target: Target) -> bool:
        """Whether a verdict row of ``reviewer`` on ``target`` is the reviewer's to see."""
        return self.held or reviewer == self.name or target in self._revealed[0]

    @cached_property
    def unblinded(self) -> frozenset[int]:
        """The studies whose blind phase the reviewer has finished, and the closed ones."""
        return self._studies(_UNBLINDED_SQL)

    @cached_property
    def finished(self) -> frozenset[int]:
        """The studies the reviewer has finished (blind and informed), and the closed ones."""
        return self._studies(_FINISHED_SQL)

    def _studies(self, sql: str) -> frozenset[int]:
        # a reviewer not registered yet (id None) has answered nothing: matches no answer's id
        who = -1 if self.reviewer_id is None else self.reviewer_id
        return frozenset(int(s) for (s,) in self._tx.rows(sql, (who,)))


def check_reader(rights: Rights, viewer: str | None, name: str) -> None:
    """Refuse to read as ``name`` on a connection that the server holds to ``viewer``'s sight (a
    reviewer's role reads as itself only; a lead, the owner and a file may read as anyone)."""
    if not rights.reads_all and name != viewer:
        raise StoreRightsError(f"the role {rights.role} reads the review as {viewer} only, not "
                               f"as {name}")


def look(tx: Tx, viewer: str | None, held: bool = False) -> Tx:
    """``tx`` with the sight of ``viewer`` (None: everything)."""
    tx.sight = None if viewer is None else Sight(tx, viewer, held)
    return tx


def held(db: Engine, viewer: str | None) -> bool:
    """Whether the server holds ``db``'s connection to ``viewer``'s sight already: a role that may
    not read everything reads as itself only (:meth:`Store.as_reviewer` refuses another name)."""
    return viewer is not None and not db.rights.reads_all


def read(db: Engine, viewer: str | None, fn: Callable[[Tx], T], doing: str = "reading") -> T:
    """``db.read(fn)`` as ``viewer`` sees the review."""
    by_server = held(db, viewer)
    return db.read(lambda tx: fn(look(tx, viewer, by_server)), doing)


def write(db: Engine, viewer: str | None, fn: Callable[[Tx], T], doing: str = "writing to") -> T:
    """``db.write(fn)`` as ``viewer`` sees the review (what it reads on the way)."""
    by_server = held(db, viewer)
    return db.write(lambda tx: fn(look(tx, viewer, by_server)), doing)
