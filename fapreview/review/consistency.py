"""``fapreview db check``'s search for rows that schema 7 refuses at insert but that an earlier
schema let in (a reviewer with ``psql`` could add them): links to another reviewer's rows (an
undo of someone else's verdict, a correction of someone else's answer), answers outside their
study's protocol, and rows that fapreview's own readers cannot read (a revision whose ranges name
FAP 999, provenance that is not JSON, a corrected profile or a study that does not load). Each
problem names its row; nothing is changed (the log is append-only: such a row stays, and is
reported every time).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

from ..core.errors import FapreviewError
from .columns import request_row, sample_of
from .engine.base import Tx
from .errors import StoreError
from . import profile_revisions
from .policies import parse_policy
from .queries import REQUEST_SQL, details
from .revisions import lineages
from .study import rows as study_rows

# Links of the verdict log and of the answer log that leave their own reviewer, target or trial.
_LINKS: tuple[tuple[str, str], ...] = (
    ("SELECT u.id, v.id FROM verdicts u JOIN verdicts v ON v.id = u.undoes"
     " WHERE v.reviewer_id != u.reviewer_id OR v.candidate_id != u.candidate_id"
     " OR coalesce(v.sample_id, 0) != coalesce(u.sample_id, 0) OR v.action != 'verdict'",
     "verdict #{0} undoes #{1}, which is not a verdict of its own reviewer on the same target"),
    ("SELECT u.id, v.id FROM verdicts u JOIN verdicts v ON v.id = u.supersedes"
     " WHERE v.reviewer_id != u.reviewer_id OR v.candidate_id != u.candidate_id"
     " OR coalesce(v.sample_id, 0) != coalesce(u.sample_id, 0) OR v.id >= u.id",
     "verdict #{0} supersedes #{1}, which is not an earlier verdict of its own reviewer on the "
     "same target"),
    ("SELECT a.id, b.id FROM study_answers a JOIN study_answers b ON b.id = a.supersedes"
     " WHERE b.reviewer_id != a.reviewer_id OR b.trial_id != a.trial_id OR b.phase != a.phase"
     " OR b.id >= a.id",
     "study answer #{0} corrects #{1}, which is not an earlier answer of its own reviewer to the "
     "same item and phase"),
    ("SELECT a.id, t.study_id FROM study_answers a JOIN study_trials_seen t ON t.id = a.trial_id"
     " WHERE t.study_id != a.study_id",
     "study answer #{0} answers a trial of study {1}, not of its own study"),
    ("SELECT a.id, a.study_id FROM study_answers a JOIN reviewers p ON p.id = a.reviewer_id"
     " WHERE EXISTS (SELECT 1 FROM study_panel x WHERE x.study_id = a.study_id)"
     " AND NOT EXISTS (SELECT 1 FROM study_panel x WHERE x.study_id = a.study_id AND x.name = p.name)",
     "study answer #{0} is by a reviewer who is not on the panel of study {1}"),
)


def links(tx: Tx) -> list[str]:
    """Rows whose links leave their own reviewer, target, trial or panel."""
    return [message.format(*row) for sql, message in _LINKS for row in tx.rows(sql + " ORDER BY 1")]


def labels(tx: Tx) -> list[str]:
    """Blind answers whose label is not one of their study's choices."""
    choices = {int(sid): set(_choices(settings)) for sid, settings in tx.rows(
        "SELECT id, settings FROM studies")}
    return [f"study answer #{aid} chose {label!r}, which is not one of study {sid}'s choices"
            for aid, sid, label in tx.rows("SELECT id, study_id, label FROM study_answers"
                                           " WHERE phase = 'blind' ORDER BY id")
            if label not in choices.get(int(sid), set())]


def _choices(settings: Any) -> list[Any]:
    try:
        found = json.loads(settings).get("choices")
    except (TypeError, ValueError, AttributeError):
        return []
    return found if isinstance(found, list) else []


def unreadable(tx: Tx) -> list[str]:
    """Rows that fapreview's own readers refuse, each named: requests, candidates with their
    samples, revisions, corrected profiles and studies."""
    out: list[str] = []
    out += _each(tx, REQUEST_SQL, lambda r: request_row(r), lambda r: f"request {r[0]}")
    out += _each(tx, "SELECT id, seed, fap_values FROM samples ORDER BY id",
                 lambda r: sample_of(r[1], r[2], f"sample row {r[0]}"), lambda r: f"sample row {r[0]}")
    found: list[str] = []
    details(tx, parse_policy(None), None, found)
    out += found
    out += _each(tx, "SELECT c.id FROM candidates c JOIN revisions r ON r.id = c.revision_id"
                     " ORDER BY c.id", lambda r: lineages(tx, [int(r[0])]),
                 lambda r: f"the revision that made candidate {r[0]}")
    out += _each(tx, "SELECT id, faps, samples, trace, provenance FROM revisions ORDER BY id",
                 _revision_json, lambda r: f"revision #{r[0]}")
    out += _each(tx, "SELECT id FROM profile_revisions ORDER BY id",
                 lambda r: profile_revisions.rows(tx, int(r[0])),
                 lambda r: f"corrected profile #{r[0]}")
    out += _each(tx, "SELECT id FROM studies ORDER BY id",
                 lambda r: study_rows.study(tx, int(r[0])), lambda r: f"study {r[0]}")
    return out


def _revision_json(r: Any) -> None:
    """A revision's own JSON columns as its readers take them (its candidate is read as any)."""
    for text in r[1:]:
        json.loads(text)


def _each(tx: Tx, sql: str, read: Callable[[Any], object], name: Callable[[Any], str]) -> list[str]:
    out = []
    for row in tx.rows(sql):
        try:
            read(row)
        except (StoreError, FapreviewError, ValueError, TypeError, KeyError, IndexError,
                AttributeError) as err:
            out.append(f"{name(row)} cannot be read: {err}")
    return out


#: The parts of ``db check`` this module adds (:func:`fapreview.review.checking.report`).
CHECKS: tuple[tuple[str, Callable[[Tx], list[str]]], ...] = (
    ("the links between rows", links),
    ("the study answers' labels", labels),
    ("the rows fapreview reads back", unreadable),
)
