"""``fapreview study report ID -o DIR``: a study's results as files a paper's supplement holds.

``answers.csv`` (one row per reviewer and trial: both phases' current answers), ``items.csv``
(one row per trial), ``reviewers.csv``, ``summary.json`` (every coefficient, per trial the
recognition rate), ``report.html`` and its PNG figures. The folder must be new or empty and is
written whole or not at all (the export's way: a hidden folder renamed into place). Nothing in it
depends on when or on which engine it was made: no times of day, rows in a fixed order, seeded
bootstraps and reproducible PNGs, so the same answers give the same bytes.

The ``shows`` column (and field of ``summary.json``, the HTML and the figures' labels) says what a
face is as people name it: ``12/1`` is candidate 12's first sample, counted from 1 as in the app,
the export's ``summary.csv`` and on the command line, so a reader can type it into ``review show``;
a control shows its library profile's name. The report is read by people; the store's own form
(``12/0``, :attr:`~fapreview.review.records.Target.key`) stays in the study's stored rows.
"""

from __future__ import annotations

import csv
import html
import io
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ...core.datafile import dumps
from ..errors import ExportError
from ..folder_write import write_folder  # the export's atomic write, shared
from .plots import FIGURES, render_all
from .records import Study
from .results import REPS, Coefficient, Results, ReviewerResult, TrialResult, compute

FILES = ("answers.csv", "items.csv", "reviewers.csv", "summary.json", "report.html")


def build_report(study: Study, log: Sequence[Any], sessions: Mapping[str, Any],
                 figures: bool = True) -> dict[str, bytes]:
    """File name -> bytes of the whole report (without the PNGs when ``figures`` is False)."""
    results = compute(study, log, dict(sessions))
    files = {"answers.csv": _answers_csv(results), "items.csv": _items_csv(results),
             "reviewers.csv": _reviewers_csv(results),
             "summary.json": dumps(summary(results)).encode("utf-8")}
    if figures:
        files.update(render_all(results))
    files["report.html"] = _html(results, figures).encode("utf-8")
    return files


def write_report(files: Mapping[str, bytes], out_dir: str | os.PathLike[str]) -> Path:
    """Write ``files`` into ``out_dir``, which must be new or empty, whole or not at all."""
    out = Path(out_dir)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise ExportError(f"{out} is not a new or empty folder; write the report into another -o")
    write_folder(out, files)
    return out


def _number(x: float | None) -> str:
    return "" if x is None else f"{x:.6g}"


def _csv(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> bytes:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return buf.getvalue().encode("utf-8")


def _where(trial: Any) -> str:
    """What the trial shows, in people's numbering (the module's docstring)."""
    return str(trial.target) if trial.target is not None else str(trial.source.get("profile", ""))


def _answers_csv(r: Results) -> bytes:
    header = ("study", "reviewer", "item", "kind", "shows", "intended", "chosen", "recognised",
              "intensity", "confidence", "similarity", "seconds", "similarity_seconds",
              "corrected")
    corrected = {(a.reviewer, a.number) for both in r.current.values() for a in both.values()
                 if a.supersedes is not None}
    rows = []
    for (who, number), both in sorted(r.current.items()):
        trial = r.study.trial(number)
        blind, informed = both.get("blind"), both.get("informed")
        rows.append((r.study.id, who, number, trial.kind, _where(trial), trial.intended,
                     blind.label if blind else "",
                     "" if blind is None else int(blind.label == trial.intended),
                     blind.intensity if blind else "", blind.confidence if blind else "",
                     informed.similarity if informed else "",
                     _number(blind.seconds) if blind else "",
                     _number(informed.seconds) if informed else "",
                     int((who, number) in corrected)))
    return _csv(header, rows)


def _trial_row(t: TrialResult) -> tuple[Any, ...]:
    low, high = t.ci95 or (None, None)
    return (t.trial.number, t.trial.kind, _where(t.trial), t.trial.intended, t.answers,
            t.recognised, _number(t.rate), _number(low), _number(high), t.top or "",
            _number(t.intensity), _number(t.confidence), _number(t.similarity),
            t.similarity_answers)


def _items_csv(r: Results) -> bytes:
    header = ("item", "kind", "shows", "intended", "blind_answers", "recognised",
              "recognition_rate", "ci95_low", "ci95_high", "most_chosen", "intensity_median",
              "confidence_median", "similarity_median", "similarity_answers")
    rows = sorted((_trial_row(t) for t in r.items + r.controls), key=lambda row: row[0])
    return _csv(header, rows)


def _reviewers_csv(r: Results) -> bytes:
    header = ("reviewer", "on_panel", "session_seed", "blind_answers", "blind_trials",
              "informed_answers", "informed_trials", "agreement_with_rest", "catch_correct",
              "catch_trials", "median_seconds_blind", "median_seconds_informed", "blind_order",
              "informed_order")
    rows = [(p.name, int(p.on_panel), "" if p.session is None else p.session.seed, p.blind,
             len(r.study.trials), p.informed, len(r.study.items), _number(p.agreement),
             p.catch_correct, p.catch_trials, _number(p.seconds_blind),
             _number(p.seconds_informed),
             "" if p.session is None else " ".join(map(str, p.session.blind)),
             "" if p.session is None else " ".join(map(str, p.session.informed)))
            for p in r.reviewers]
    return _csv(header, rows)


def _coefficient_dict(c: Coefficient) -> dict[str, Any]:
    if c.estimate is None:
        return {"value": None, "ci95": [None, None], "units": 0, "why_not": c.why_not}
    return c.estimate.as_dict()


def _trial_dict(t: TrialResult) -> dict[str, Any]:
    return {"item": t.trial.number, "kind": t.trial.kind, "shows": _where(t.trial),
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


def summary(r: Results) -> dict[str, Any]:
    """``summary.json``: the protocol, every coefficient (``fleiss_kappa`` and
    ``krippendorff_alpha_nominal`` as numbers, their intervals beside them), per trial its
    figures, per reviewer theirs, and the confusion counts."""
    out: dict[str, Any] = {
        "format": "fapreview-study-report", "version": 1,
        "study": {"id": r.study.id, "name": r.study.name, "seed": r.study.seed,
                  "created_by": r.study.created_by, "panel": list(r.study.panel),
                  "settings": r.study.settings.as_dict(), "bootstrap_resamples": REPS},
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


def _rows_html(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>\n"
                   for row in rows)
    return f"<table>\n<tr>{head}</tr>\n{body}</table>\n"


def _html(r: Results, figures: bool) -> str:
    s = r.study
    coefficients = [(c.name, "—" if c.estimate is None else f"{c.estimate.value:.3f}",
                     "" if c.estimate is None or c.estimate.low is None else
                     f"[{c.estimate.low:.3f}, {c.estimate.high:.3f}]",
                     c.why_not or (c.estimate.units if c.estimate else "")) for c in r.coefficients]
    trials = [_trial_row(t) for t in sorted(r.items + r.controls, key=lambda t: t.trial.number)]
    people = [(p.name, p.blind, p.informed, _number(p.agreement),
               f"{p.catch_correct}/{p.catch_trials}", _number(p.seconds_blind),
               _number(p.seconds_informed)) for p in r.reviewers]
    parts = [
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">",
        f"<title>{html.escape(s.name)}: recognition study {s.id}</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:"
        "collapse;font-size:13px}td,th{border:1px solid #ccc;padding:2px 6px}</style></head><body>",
        f"<h1>{html.escape(s.name)} (study {s.id})</h1>",
        f"<p>{len(s.items)} items and {len(s.controls)} controls, shown as a "
        f"{html.escape(s.settings.mode)}; choices: {html.escape(', '.join(s.choices))}; panel: "
        f"{html.escape(', '.join(s.panel) or 'open')}; seed {s.seed}; made by "
        f"{html.escape(s.created_by)}. Blind phase: the face alone, a label, intensity 1-5, "
        "confidence 1-5; informed phase: the intended word, similarity 1-7.</p>",
        "<h2>Agreement</h2>", _rows_html(("coefficient", "value", "bootstrap 95 %", "units"),
                                         coefficients),
    ]
    if figures:
        parts += [f"<h2>{html.escape(title)}</h2>\n<img src=\"{name}\" alt=\"{html.escape(title)}\">"
                  for name, title in FIGURES]
    parts += ["<h2>Items and controls</h2>", _rows_html(
        ("item", "kind", "shows", "intended", "answers", "recognised", "rate", "ci95 low",
         "ci95 high", "most chosen", "intensity", "confidence", "similarity", "similarity n"),
        trials), "<h2>Reviewers</h2>", _rows_html(
        ("reviewer", "blind", "informed", "agreement with the rest", "catch trials",
         "median s (blind)", "median s (informed)"), people), "</body></html>\n"]
    return "\n".join(parts)
