"""The online raters' runs in the store: ``fapreview study import`` writes each run checked by
:mod:`.web.data` (the lead only, into an open study, every run once), in one transaction with
all the others of the same import, or none.

Online raters are not reviewers: a run's participant is a random id the page drew (``p-`` and 12
hex digits), stored in ``online_runs`` and never in ``reviewers``, so that nobody online can be
named or take a reviewer's place in the lab panel's statistics.
"""

from __future__ import annotations

from collections.abc import Sequence

from ...core.datafile import dumps
from ..db import utc_now
from ..engine.base import Tx
from ..verdicts import reviewer_id
from . import rows
from .protocol import StudyError
from .records import OnlineRun, Study
from .web.data import ParsedRun


class ImportProblems(StudyError):
    """Several files that cannot be imported: one line each (``lines``); nothing was stored."""

    def __init__(self, lines: Sequence[str]) -> None:
        super().__init__("; ".join(lines))
        self.lines = tuple(lines)


def already_there(tx: Tx, study_id: int, runs: Sequence[ParsedRun]) -> list[str]:
    """One line per run that the store holds already (its id is drawn per run by the page), or
    whose participant id has a run in the study already."""
    held = {h.run: h for h in rows.runs_by_id(tx, [r.run for r in runs])}
    taken = {r.participant for r in rows.online_runs(tx, study_id)}
    lines = []
    for r in runs:
        if r.run in held:
            lines.append(f"{r.source}: run {r.run} was imported already (from "
                         f"{held[r.run].source} on {held[r.run].imported}); nothing was imported")
        elif r.participant in taken:
            lines.append(f"{r.source}: participant {r.participant} has a run in study {study_id} "
                         "already (the page draws a participant id per run); nothing was imported")
    return lines


def store_runs(tx: Tx, study: Study, lead: str, runs: Sequence[ParsedRun]) -> list[OnlineRun]:
    """Insert ``runs`` (already checked against ``study`` and against each other) under the
    name ``lead`` (the caller checked it is the lead's: :mod:`.roles`)."""
    if study.closed is not None:
        raise StudyError(f"study {study.id} is closed (on {study.closed.closed} by "
                         f"{study.closed.closed_by}): its answers are final, and no run is added")
    problems = already_there(tx, study.id, runs)  # again: another import may have come between
    if problems:
        raise ImportProblems(problems)
    trials = {t.number: t.id for t in study.trials}
    who, now = reviewer_id(tx, lead), utc_now()
    for r in runs:
        run_id = tx.insert(
            "INSERT INTO online_runs (study_id, participant, run, bundle, seed, blind_order,"
            " informed_order, attention, data_digest, source, imported, imported_by)"
            " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
            (study.id, r.participant, r.run, r.bundle, r.seed, dumps(list(r.blind), None),
             dumps(list(r.informed), None), r.attention, r.digest, r.source, now, who))
        tx.executemany(
            "INSERT INTO online_answers (run_id, trial_id, phase, label, intensity, confidence,"
            " similarity, seconds) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
            [(run_id, trials[a.number], a.phase, a.label, a.intensity, a.confidence, a.similarity,
              a.seconds) for a in r.answers])
    return rows.online_runs(tx, study.id)[-len(runs):] if runs else []
