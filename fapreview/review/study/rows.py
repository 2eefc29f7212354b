"""The SQL of recognition studies: a study with its trials and panel, sessions, the answer log,
the list of studies, and each stored target's figures from the latest study that tested it.

Each function runs inside a transaction the caller opened (one snapshot); rows become the records
of :mod:`fapreview.review.study.records`. Nothing is ordered by text in SQL (collations differ
between the engines): names are sorted here. Trials are read through ``study_trials_seen``
(``migrations/0007``), and what the transaction's reader may not see yet (``tx.sight``,
:mod:`..sight`) reads as hidden: a trial's intended word and what it shows before their blind phase
is over, the other reviewers' answers before they have finished the study.
"""

from __future__ import annotations

import json
import statistics
from collections.abc import Sequence
from typing import Any

from ...core.jsonio import values_from_dict
from ...core.review_terms import Target
from ..engine.base import Tx
from .protocol import StudyError
from .records import (Answer, Closure, Figures, Group, OnlineRun, Session, Settings, Study,
                      StudyRow, Trial)

#: The study tables a copy of the review carries (``fapreview db copy``), in the order their rows
#: may be copied, with their columns.
COPIED_COLUMNS: dict[str, str] = {
    "studies": "id, name, created, created_by, seed, settings",
    "study_trials": "id, study_id, number, kind, candidate_id, sample_id, intended, fap_values, source",
    "study_panel": "study_id, name",
    "study_sessions": "id, study_id, reviewer_id, seed, blind_order, informed_order, created",
    "study_answers": "id, study_id, trial_id, reviewer_id, phase, label, intensity, confidence,"
                     " similarity, seconds, created, supersedes, uuid",
    "online_runs": "id, study_id, participant, run, bundle, seed, blind_order, informed_order,"
                   " attention, data_digest, source, imported, imported_by",
    "online_answers": "id, run_id, trial_id, phase, label, intensity, confidence, similarity, seconds",
    # last: a closed study takes no answer and no run (the triggers of the online raters' step)
    "study_closures": "study_id, closed, closed_by",
}



def everything(tx: Tx) -> dict[str, list[list[Any]]]:
    """Every row of the study tables as plain values, sorted in Python (names sort differently in
    the engines' collations): what a verified copy compares on both sides."""
    return {table: sorted([list(r) for r in tx.rows(f"SELECT {columns} FROM {table}")],
                          key=lambda r: [str(v) for v in r])
            for table, columns in COPIED_COLUMNS.items()}


ANSWER_SQL = (
    "SELECT a.id, a.study_id, t.number, p.name, a.phase, a.label, a.intensity, a.confidence,"
    " a.similarity, a.seconds, a.created, a.supersedes, a.uuid"
    " FROM study_answers a JOIN study_trials_seen t ON t.id = a.trial_id"
    " JOIN reviewers p ON p.id = a.reviewer_id"
)


def answer_of(r: Sequence[Any]) -> Answer:
    return Answer(int(r[0]), int(r[1]), int(r[2]), r[3], r[4], r[5], r[6], r[7], r[8], r[9],
                  r[10], r[11], r[12])


def study(tx: Tx, study_id: int, shown: bool = True) -> Study:
    """The study ``study_id`` with its trials (number order) and panel, or a clear refusal.
    ``shown`` False leaves each trial's values and source empty: what an answer needs, read
    without parsing every face's FAPs (most of an answer's time otherwise)."""
    head = tx.rows("SELECT s.id, s.name, s.created, p.name, s.seed, s.settings FROM studies s"
                   " JOIN reviewers p ON p.id = s.created_by WHERE s.id = ?", (study_id,))
    if not head:
        known = [r[0] for r in tx.rows("SELECT id FROM studies ORDER BY id")]
        raise StudyError(f"there is no study {study_id} in {tx.location}"
                         + (f" (its studies: {', '.join(map(str, known))})" if known else
                            "; make one with `fapreview study create`"))
    sid, name, created, by, seed, settings = head[0]
    hidden = tx.sight is not None and int(sid) not in tx.sight.unblinded
    trials = tuple(
        Trial(int(tid), int(number), kind,
              None if cid is None or hidden else Target(int(cid), idx),
              None if hidden else intended, values_from_dict(json.loads(values)) if shown else {},
              json.loads(source) if shown and source is not None and not hidden else {})
        for tid, number, kind, cid, idx, intended, values, source in tx.rows(
            "SELECT t.id, t.number, t.kind, t.candidate_id, sm.idx, t.intended,"
            + (" t.fap_values, t.source" if shown else " NULL, NULL")
            + " FROM study_trials_seen t LEFT JOIN samples sm ON sm.id = t.sample_id"
            " WHERE t.study_id = ? ORDER BY t.number", (sid,)))
    panel = tuple(sorted(r[0] for r in tx.rows("SELECT name FROM study_panel WHERE study_id = ?",
                                                (sid,))))
    closed = tx.rows("SELECT c.closed, p.name FROM study_closures c JOIN reviewers p"
                     " ON p.id = c.closed_by WHERE c.study_id = ?", (sid,))
    return Study(int(sid), name, created, by, int(seed), panel,
                 Settings.from_dict(json.loads(settings)), trials,
                 Closure(closed[0][0], closed[0][1]) if closed else None)


def sessions(tx: Tx, study_id: int, reviewer: str | None = None) -> dict[str, Session]:
    """Reviewer -> their recorded order in the study (one reviewer's, or everybody's)."""
    where, args = ("", (study_id,)) if reviewer is None else (" AND p.name = ?", (study_id, reviewer))
    return {name: Session(name, int(seed), tuple(json.loads(blind)), tuple(json.loads(informed)),
                          created)
            for name, seed, blind, informed, created in tx.rows(
                "SELECT p.name, x.seed, x.blind_order, x.informed_order, x.created"
                " FROM study_sessions x JOIN reviewers p ON p.id = x.reviewer_id"
                " WHERE x.study_id = ?" + where, args)}


def answers(tx: Tx, study_id: int, reviewer: str | None = None) -> list[Answer]:
    """The answer log of a study (or of one reviewer in it), oldest first: what the reader may
    see of it."""
    where, args = ("", (study_id,)) if reviewer is None else (" AND p.name = ?", (study_id, reviewer))
    found = [answer_of(r) for r in tx.rows(ANSWER_SQL + " WHERE a.study_id = ?" + where
                                           + " ORDER BY a.id", args)]
    return [a for a in found if answer_seen(tx, a.study_id, a.reviewer)]


def answer_seen(tx: Tx, study_id: int, reviewer: str) -> bool:
    """Whether an answer of ``reviewer`` to study ``study_id`` is the reader's to see."""
    sight = tx.sight
    return sight is None or reviewer == sight.name or study_id in sight.finished


def answer_by_uuid(tx: Tx, uid: str) -> Answer | None:
    found = tx.rows(ANSWER_SQL + " WHERE a.uuid = ?", (uid,))
    return answer_of(found[0]) if found else None


def listing(tx: Tx) -> list[StudyRow]:
    """Every study with its counts, in id order."""
    counts: dict[int, dict[str, int]] = {}
    for sid, kind, n in tx.rows("SELECT study_id, kind, count(*) FROM study_trials_seen"
                                " GROUP BY study_id, kind"):
        counts.setdefault(sid, {})[kind] = int(n)
    answered: dict[int, tuple[int, int]] = {}
    for sid, who, n in tx.rows("SELECT a.study_id, p.name, count(*) FROM study_answers a"
                               " JOIN reviewers p ON p.id = a.reviewer_id"
                               " GROUP BY a.study_id, p.name"):
        if answer_seen(tx, sid, who):
            total, people = answered.get(sid, (0, 0))
            answered[sid] = (total + int(n), people + 1)
    panels: dict[int, list[str]] = {}
    for sid, name in tx.rows("SELECT study_id, name FROM study_panel"):
        panels.setdefault(sid, []).append(name)
    out = []
    for sid, name, created, settings in tx.rows(
            "SELECT id, name, created, settings FROM studies ORDER BY id"):
        c = counts.get(sid, {})
        n, who = answered.get(sid, (0, 0))
        out.append(StudyRow(int(sid), name, created, json.loads(settings).get("mode", "still"),
                            c.get("item", 0), c.get("control", 0),
                            tuple(sorted(panels.get(sid, []))), n, who))
    return out


_FIGURES_SQL: dict[Group, str] = {
    "lab": "SELECT t.study_id, s.name, t.number, t.candidate_id, sm.idx, t.intended, a.reviewer_id,"
           " a.phase, a.label, a.similarity"
           " FROM study_answers a JOIN study_trials_seen t ON t.id = a.trial_id"
           " JOIN studies s ON s.id = t.study_id LEFT JOIN samples sm ON sm.id = t.sample_id"
           " WHERE t.kind = 'item' AND t.intended IS NOT NULL",
    # the runs that passed the attention check; a run answers each trial once
    "online": "SELECT t.study_id, s.name, t.number, t.candidate_id, sm.idx, t.intended, a.run_id,"
              " a.phase, a.label, a.similarity"
              " FROM online_answers a JOIN online_runs r ON r.id = a.run_id"
              " JOIN study_trials_seen t ON t.id = a.trial_id"
              " JOIN studies s ON s.id = t.study_id LEFT JOIN samples sm ON sm.id = t.sample_id"
              " WHERE t.kind = 'item' AND t.intended IS NOT NULL AND r.attention = 'passed'",
}


def figures(tx: Tx, candidate_ids: Sequence[int] | None = None,
            group: Group = "lab") -> dict[Target, Figures]:
    """Stored target -> its figures from the latest study that has a blind answer on it from
    ``group`` (of the candidates ``candidate_ids``, or all): the share of its blind answers that
    chose the intended word and the median similarity, over each rater's current answers. A
    reader who may not see every answer of a study yet (they have not finished it, and it is
    open) gets no figures from it."""
    where, args = tx.in_ids("t.candidate_id", candidate_ids)
    if tx.sight is not None:
        studies, more = tx.in_ids("t.study_id", sorted(tx.sight.finished))
        where, args = where + studies, args + more
    latest: dict[tuple[int, int, int, str], tuple[Any, ...]] = {}
    heads: dict[tuple[int, int], tuple[str, Target, str]] = {}
    for sid, name, number, cid, idx, intended, who, phase, label, similarity in tx.rows(
            _FIGURES_SQL[group] + where + " ORDER BY a.id", args):
        latest[(sid, number, who, phase)] = (label, similarity)
        heads[(sid, number)] = (name, Target(int(cid), idx), intended)
    tallies: dict[tuple[int, int], tuple[list[bool], list[int]]] = {}
    for (sid, number, _, phase), (label, similarity) in latest.items():
        hits, ratings = tallies.setdefault((sid, number), ([], []))
        if phase == "blind":
            hits.append(label == heads[(sid, number)][2])
        else:
            ratings.append(int(similarity))
    out: dict[Target, Figures] = {}
    for (sid, number), (hits, ratings) in sorted(tallies.items()):
        name, target, intended = heads[(sid, number)]
        if not hits:
            continue  # a study counts for a target once it has a blind answer on it
        out[target] = Figures(sid, name, number, intended, sum(hits) / len(hits), len(hits),
                              float(statistics.median(ratings)) if ratings else None, len(ratings),
                              group)
    return out


_RUN_SQL = (
    "SELECT r.study_id, r.id, r.participant, r.run, r.bundle, r.seed, r.blind_order,"
    " r.informed_order, r.attention, r.source, r.imported, p.name"
    " FROM online_runs r JOIN reviewers p ON p.id = r.imported_by"
)


def online_runs(tx: Tx, study_id: int) -> list[OnlineRun]:
    """The study's imported runs, in the order they were imported: what the reader may see of
    them (as the lab panel's answers: :func:`online_seen`)."""
    if not online_seen(tx, study_id):
        return []
    return [_run_of(r) for r in tx.rows(_RUN_SQL + " WHERE r.study_id = ? ORDER BY r.id",
                                        (study_id,))]


def runs_by_id(tx: Tx, runs: Sequence[str]) -> list[OnlineRun]:
    """Runs already imported (into any study the reader may see the runs of) under one of these
    run ids."""
    return [_run_of(r) for value in runs for r in tx.rows(_RUN_SQL + " WHERE r.run = ?", (value,))
            if online_seen(tx, int(r[0]))]


def online_seen(tx: Tx, study_id: int) -> bool:
    """Whether the online raters' runs and answers of study ``study_id`` are the reader's to see:
    as the other reviewers' answers are (the lead's, and a reviewer's once they have finished the
    study or it is closed)."""
    return tx.sight is None or study_id in tx.sight.finished


def _run_of(r: Sequence[Any]) -> OnlineRun:
    _, i, who, run, bundle, seed, blind, informed, attention, source, imported, by = r
    return OnlineRun(int(i), who, run, bundle, int(seed), tuple(json.loads(blind)),
                     tuple(json.loads(informed)), attention, source, imported, by)


def online_answers(tx: Tx, study_id: int) -> list[Answer]:
    """Every imported answer of the study as an :class:`Answer` whose reviewer is the run's
    participant (the runs that failed the attention check too: the caller keeps them apart), as
    the reader may see them (:func:`online_seen`)."""
    if not online_seen(tx, study_id):
        return []
    return [Answer(int(i), study_id, int(number), who, phase, label, intensity, confidence,
                   similarity, seconds, imported, None, None)
            for i, number, who, phase, label, intensity, confidence, similarity, seconds, imported
            in tx.rows("SELECT a.id, t.number, r.participant, a.phase, a.label, a.intensity,"
                       " a.confidence, a.similarity, a.seconds, r.imported"
                       " FROM online_answers a JOIN online_runs r ON r.id = a.run_id"
                       " JOIN study_trials_seen t ON t.id = a.trial_id WHERE r.study_id = ?"
                       " ORDER BY a.id", (study_id,))]
