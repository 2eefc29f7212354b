"""The report's tables: ``answers.csv``, ``items.csv``, ``reviewers.csv``, ``excluded.csv`` and
``summary.json``, for each group of raters (the lab panel, the online raters) that answered.

Every CSV row begins with ``report`` (``interim`` while the study is open, ``final`` once it is
closed) and ``group`` (``lab`` or ``online``), so that no file of an interim report can pass for a
final one, and the two groups sit in one table side by side. Rows are in a fixed order (group,
then rater or trial), so the same answers give the same bytes from either engine.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ...core.csvtext import csv_text
from .records import OnlineRun, Study
from .report_parts import Part, where
from .results import REPS, Coefficient, Results, ReviewerResult, TrialResult


def number(x: float | None) -> str:
    return "" if x is None else f"{x:.6g}"


def _csv(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> bytes:
    return csv_text(header, rows).encode("utf-8")  # a name "=..." is text to a spreadsheet


def answers_csv(status: str, parts: Sequence[Part]) -> bytes:
    header = ("report", "group", "study", "reviewer", "item", "kind", "shows", "intended",
              "chosen", "recognised", "intensity", "confidence", "similarity", "seconds",
              "similarity_seconds", "corrected")
    return _csv(header, [(status, p.group, *row) for p in parts if p.results
                         for row in _answer_rows(p.results)])


def _answer_rows(r: Results) -> list[tuple[Any, ...]]:
    corrected = {(a.reviewer, a.number) for both in r.current.values() for a in both.values()
                 if a.supersedes is not None}
    rows = []
    for (who, n), both in sorted(r.current.items()):
        trial = r.study.trial(n)
        blind, informed = both.get("blind"), both.get("informed")
        rows.append((r.study.id, who, n, trial.kind, where(trial), trial.intended,
                     blind.label if blind else "",
                     "" if blind is None else int(blind.label == trial.intended),
                     blind.intensity if blind else "", blind.confidence if blind else "",
                     informed.similarity if informed else "",
                     number(blind.seconds) if blind else "",
                     number(informed.seconds) if informed else "",
                     int((who, n) in corrected)))
    return rows


def trial_row(t: TrialResult) -> tuple[Any, ...]:
    low, high = t.ci95 or (None, None)
    return (t.trial.number, t.trial.kind, where(t.trial), t.trial.intended, t.answers,
            t.recognised, number(t.rate), number(low), number(high), t.top or "",
            number(t.intensity), number(t.confidence), number(t.similarity),
            t.similarity_answers)


def items_csv(status: str, parts: Sequence[Part]) -> bytes:
    header = ("report", "group", "item", "kind", "shows", "intended", "blind_answers",
              "recognised", "recognition_rate", "ci95_low", "ci95_high", "most_chosen",
              "intensity_median", "confidence_median", "similarity_median", "similarity_answers")
    rows = []
    for p in parts:
        if p.results:
            rows += [(status, p.group, *row) for row in sorted(
                (trial_row(t) for t in p.results.items + p.results.controls), key=lambda r: r[0])]
    return _csv(header, rows)


def reviewers_csv(status: str, parts: Sequence[Part]) -> bytes:
    header = ("report", "group", "reviewer", "on_panel", "session_seed", "blind_answers",
              "blind_trials", "informed_answers", "informed_trials", "agreement_with_rest",
              "catch_correct", "catch_trials", "median_seconds_blind", "median_seconds_informed",
              "blind_order", "informed_order")
    rows = []
    for part in parts:
        if part.results is None:
            continue
        r = part.results
        seeds = {run.participant: run for run in part.runs}
        for p in r.reviewers:
            run = seeds.get(p.name)
            seed = p.session.seed if p.session else (run.seed if run else "")
            blind = p.session.blind if p.session else (run.blind if run else ())
            informed = p.session.informed if p.session else (run.informed if run else ())
            rows.append((status, part.group, p.name, int(p.on_panel), seed, p.blind,
                         len(r.study.trials), p.informed, len(r.study.items), number(p.agreement),
                         p.catch_correct, p.catch_trials, number(p.seconds_blind),
                         number(p.seconds_informed), " ".join(map(str, blind)),
                         " ".join(map(str, informed))))
    return _csv(header, rows)


def excluded_csv(status: str, runs: Sequence[OnlineRun]) -> bytes:
    """The online runs kept apart (failed the attention check): stored, reported, never counted."""
    header = ("report", "group", "participant", "run", "seed", "attention", "source", "imported")
    return _csv(header, [(status, "online", r.participant, r.run, r.seed, r.attention, r.source,
                          r.imported) for r in runs if not r.counted])


def _coefficient_dict(c: Coefficient) -> dict[str, Any]:
    if c.estimate is None:
        return {"value": None, "ci95": [None, None], "units": 0, "why_not": c.why_not}
    return c.estimate.as_dict()


def _trial_dict(t: TrialResult) -> dict[str, Any]:
    return {"item": t.trial.number, "kind": t.trial.kind, "shows": where(t.trial),
            "intended": t.trial.intended, "blind_answers": t.answers, "recognised": t.recognised,
            "recognition_rate": None if t.rate is None else round(t.rate, 6),
            "ci95": None if t.ci95 is None else [round(x, 6) for x in t.ci95],
            "most_chosen": t.top, "intensity_median": t.intensity,
            "confidence_median": t.confidence, "similarity_median": t.similarity,
            "similarity_answers": t.similarity_answers, "source": dict(t.trial.source)}


def _reviewer_dict(p: ReviewerResult) -> dict[str, Any]:
    return {"reviewer": p.name, "on_panel": p.on_panel,
            "session_seed": None if p.session is None else p.session.seed,
            "blind_answers": p.blind, "informed_answers": p.informed,
            "agreement_with_rest": None if p.agreement is None else round(p.agreement, 6),
            "catch_correct": p.catch_correct, "catch_trials": p.catch_trials,
            "median_seconds_blind": p.seconds_blind, "median_seconds_informed": p.seconds_informed}


def group_summary(r: Results | None) -> dict[str, Any]:
    """One group's part of ``summary.json`` (empty lists and no coefficients without answers)."""
    if r is None:
        return {"answers": 0, "items": [], "controls": [], "reviewers": [], "coefficients": {},
                "confusion": {}, "fleiss_kappa": None, "fleiss_kappa_ci95": [None, None],
                "krippendorff_alpha_nominal": None, "krippendorff_alpha_nominal_ci95": [None, None]}
    out: dict[str, Any] = {
        "answers": sum(len(both) for both in r.current.values()),
        "items": [_trial_dict(t) for t in r.items],
        "controls": [_trial_dict(t) for t in r.controls],
        "reviewers": [_reviewer_dict(p) for p in r.reviewers],
        "coefficients": {c.name: _coefficient_dict(c) for c in r.coefficients},
        "confusion": {kind: {"rows": list(rows), "columns": list(cols), "counts": m.tolist()}
                      for kind, (rows, cols, m) in (("items", r.confusion_items),
                                                    ("controls", r.confusion_controls))},
    }
    for name in ("fleiss_kappa", "krippendorff_alpha_nominal"):
        out[name] = out["coefficients"][name]["value"]
        out[f"{name}_ci95"] = out["coefficients"][name]["ci95"]
    return out


def summary(study: Study, status: str, parts: Sequence[Part],
            runs: Sequence[OnlineRun]) -> dict[str, Any]:
    """``summary.json``: the protocol, whether the report is interim or final, the lab panel's
    figures at the top level (every coefficient, ``fleiss_kappa`` and
    ``krippendorff_alpha_nominal`` as numbers with their intervals beside them, per trial its
    figures, per reviewer theirs, the confusion counts), each group's under ``groups``, and the
    online runs kept apart."""
    s = study
    groups = {p.group: group_summary(p.results) for p in parts}
    lab = groups.get("lab") or group_summary(None)
    return {
        "format": "fapreview-study-report", "version": 2, "report": status,
        "closed": None if s.closed is None else {"closed": s.closed.closed,
                                                 "closed_by": s.closed.closed_by},
        "study": {"id": s.id, "name": s.name, "seed": s.seed, "created_by": s.created_by,
                  "panel": list(s.panel), "settings": s.settings.as_dict(),
                  "bootstrap_resamples": REPS},
        **{k: v for k, v in lab.items() if k != "answers"},
        "groups": groups,
        "excluded_runs": [{"participant": r.participant, "run": r.run, "attention": r.attention,
                           "source": r.source} for r in runs if not r.counted],
    }
