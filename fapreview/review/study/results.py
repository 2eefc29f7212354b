"""A study's results as a paper reports them, from its answer log: per trial the recognition rate
with a Wilson 95 % interval, the confusion of intended against chosen (items and controls apart),
Fleiss' kappa and Krippendorff's alpha (nominal) for the labels and alpha (ordinal) for the
ratings with bootstrap 95 % intervals, each reviewer's agreement with the rest and their catch
trials, and the time per judgement.

Only numbers and words: the coefficients are :mod:`fapreview.core.agreement`'s (statsmodels' and
the krippendorff package's, which the field cites). Everything is in a fixed order (reviewers by
name, trials by number) and the bootstrap is seeded by the study's seed, so the same answers give
the same results on either engine.
"""

from __future__ import annotations

import statistics
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...core.agreement import (AgreementError, Estimate, Table, agreement_with_rest, confusion,
                               estimate, fleiss_kappa, krippendorff_alpha, wilson_interval)
from .protocol import StudyError, current_answers
from .records import Answer, Phase, Session, Study, Trial

#: Bootstrap resamples behind every interval.
REPS = 1000


@dataclass(frozen=True)
class TrialResult:
    """One trial's figures: blind answers, how many chose the intended word, its rate and Wilson
    interval (None without answers), the most chosen label, and the ratings' medians."""

    trial: Trial
    answers: int
    recognised: int
    rate: float | None
    ci95: tuple[float, float] | None
    top: str | None
    intensity: float | None
    confidence: float | None
    similarity: float | None
    similarity_answers: int


@dataclass(frozen=True)
class ReviewerResult:
    """One reviewer's part: their session, how far they got, their agreement with the rest on the
    items' labels, their catch trials, and their median seconds per judgement in each phase."""

    name: str
    on_panel: bool
    session: Session | None
    blind: int
    informed: int
    agreement: float | None
    catch_correct: int
    catch_trials: int
    seconds_blind: float | None
    seconds_informed: float | None


@dataclass(frozen=True)
class Coefficient:
    """A coefficient with its bootstrap interval, or why it cannot be computed."""

    name: str
    estimate: Estimate | None
    why_not: str = ""


@dataclass(frozen=True)
class Results:
    study: Study
    reviewers: tuple[ReviewerResult, ...]
    items: tuple[TrialResult, ...]
    controls: tuple[TrialResult, ...]
    #: (rows, columns, counts) of intended (rows) against chosen (columns)
    confusion_items: tuple[tuple[str, ...], tuple[str, ...], np.ndarray]
    confusion_controls: tuple[tuple[str, ...], tuple[str, ...], np.ndarray]
    coefficients: tuple[Coefficient, ...]
    #: (reviewer, trial number, phase, seconds) of every current answer with a time
    times: tuple[tuple[str, int, Phase, float], ...]
    #: (reviewer, trial) -> the current answers of both phases
    current: dict[tuple[str, int], dict[Phase, Answer]]

    def coefficient(self, name: str) -> Coefficient:
        return next(c for c in self.coefficients if c.name == name)


#: The ordinal answers and the phase each is asked in.
_ORDINAL_FIELDS: tuple[tuple[str, Phase], ...] = (
    ("intensity", "blind"), ("confidence", "blind"), ("similarity", "informed"))

def compute(study: Study, log: Sequence[Answer], sessions: dict[str, Session]) -> Results:
    """Every figure of the report from the study, its answer log and the sessions."""
    if not log:
        raise StudyError(f"study {study.id} has no answers yet; there is nothing to report")
    latest = current_answers(log)
    current: dict[tuple[str, int], dict[Phase, Answer]] = {}
    for (who, number, phase), answer in latest.items():
        current.setdefault((who, number), {})[phase] = answer
    raters = sorted({who for (who, _, p) in latest if p == "blind"})
    items, controls = study.items, study.controls

    def table(field: str, trials: Sequence[Trial], phase: Phase = "blind") -> list[list[Any]]:
        return [[getattr(current.get((r, t.number), {}).get(phase), field, None) for t in trials]
                for r in raters]

    labels = table("label", items)
    coefficients = (
        _coefficient("fleiss_kappa", fleiss_kappa, labels, study.seed),
        _coefficient("krippendorff_alpha_nominal", krippendorff_alpha, labels, study.seed),
        *(_coefficient(f"krippendorff_alpha_ordinal_{f}", _ordinal, table(f, items, p), study.seed)
          for f, p in _ORDINAL_FIELDS),
    )
    rest = agreement_with_rest(labels) if len(raters) > 1 else [None] * len(raters)
    names = sorted(set(raters) | set(study.panel) | set(sessions))
    reviewers = tuple(_reviewer(study, n, sessions.get(n), current,
                                rest[raters.index(n)] if n in raters else None) for n in names)
    times = tuple((who, number, phase, float(a.seconds))
                  for (who, number), both in sorted(current.items())
                  for phase, a in sorted(both.items()) if a.seconds is not None)
    return Results(study, reviewers, tuple(_trial(t, raters, current) for t in items),
                   tuple(_trial(t, raters, current) for t in controls),
                   _confusion(study, items, raters, current), _confusion(study, controls, raters, current),
                   coefficients, times, current)


def _ordinal(table: Table) -> float:
    return krippendorff_alpha(table, "ordinal")


def _coefficient(name: str, statistic: Callable[[Table], float], table: Table,
                 seed: int) -> Coefficient:
    if len(table) < 2:
        return Coefficient(name, None, "needs two or more reviewers")
    try:
        return Coefficient(name, estimate(statistic, table, REPS, seed % 2**32))
    except AgreementError as err:
        return Coefficient(name, None, str(err))


def _median(values: Sequence[float]) -> float | None:
    return float(statistics.median(values)) if values else None


def _trial(trial: Trial, raters: Sequence[str],
           current: dict[tuple[str, int], dict[Phase, Answer]]) -> TrialResult:
    blind = [current[(r, trial.number)]["blind"] for r in raters
             if "blind" in current.get((r, trial.number), {})]
    informed = [a["informed"] for (_, n), a in sorted(current.items())
                if n == trial.number and "informed" in a]
    hits = sum(1 for a in blind if a.label == trial.word)
    counts: dict[str, int] = {}
    for a in blind:
        counts[str(a.label)] = counts.get(str(a.label), 0) + 1
    top = min(counts, key=lambda k: (-counts[k], k)) if counts else None
    return TrialResult(
        trial, len(blind), hits, hits / len(blind) if blind else None,
        wilson_interval(hits, len(blind)) if blind else None, top,
        _median([float(a.intensity) for a in blind if a.intensity is not None]),
        _median([float(a.confidence) for a in blind if a.confidence is not None]),
        _median([float(a.similarity) for a in informed if a.similarity is not None]), len(informed))


def _confusion(study: Study, trials: Sequence[Trial], raters: Sequence[str],
               current: dict[tuple[str, int], dict[Phase, Answer]]
               ) -> tuple[tuple[str, ...], tuple[str, ...], np.ndarray]:
    """Intended (rows, in the choice list's order) against chosen (columns: the choice list)."""
    pairs = [(t.word, str(current[(r, t.number)]["blind"].label)) for t in trials for r in raters
             if "blind" in current.get((r, t.number), {})]
    order = {c: i for i, c in enumerate(study.choices)}
    rows = tuple(sorted({t.word for t in trials}, key=lambda w: (order.get(w, len(order)), w)))
    return rows, study.choices, confusion(pairs, rows, study.choices)


def _reviewer(study: Study, name: str, session: Session | None,
              current: dict[tuple[str, int], dict[Phase, Answer]],
              agreement: float | None) -> ReviewerResult:
    mine = {n: a for (who, n), a in current.items() if who == name}
    catch = [t for t in study.controls if "blind" in mine.get(t.number, {})]
    correct = sum(1 for t in catch if mine[t.number]["blind"].label == t.word)

    def seconds(phase: Phase) -> float | None:
        return _median([float(s) for a in mine.values() if phase in a
                        for s in [a[phase].seconds] if s is not None])

    return ReviewerResult(name, name in study.panel, session,
                          sum(1 for a in mine.values() if "blind" in a),
                          sum(1 for a in mine.values() if "informed" in a), agreement, correct,
                          len(catch), seconds("blind"), seconds("informed"))
