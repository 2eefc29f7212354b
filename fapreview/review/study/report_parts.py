"""A report's groups of raters, computed once: the lab panel (reviewers) and the online raters
(the imported runs that passed the attention check), each with its own results, or None when the
group has not answered."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from .protocol import StudyError
from .records import Group, OnlineRun, ReportData
from .results import Results, compute


@dataclass(frozen=True)
class Part:
    """One group of raters and its results (None: no answers from it yet)."""

    group: Group
    results: Results | None
    runs: tuple[OnlineRun, ...] = ()


def parts(data: ReportData) -> tuple[Part, ...]:
    """The lab panel's part, then the online raters' when runs were imported; refused when nobody
    answered."""
    lab = Part("lab", compute(data.study, data.log, dict(data.sessions)) if data.log else None)
    if not data.runs:
        if lab.results is None:
            raise StudyError(f"study {data.study.id} has no answers yet; there is nothing to report")
        return (lab,)
    counted = data.online_log()
    # online raters are no panel: the study's panel names are not theirs
    alone = dataclasses.replace(data.study, panel=())
    online = Part("online", compute(alone, counted, {}) if counted else None,
                  tuple(r for r in data.runs if r.counted))
    if lab.results is None and online.results is None:
        raise StudyError(f"study {data.study.id} has no counted answers yet (every imported run "
                         "failed the attention check); there is nothing to report")
    return lab, online


def where(trial: Any) -> str:
    """What the trial shows, in people's numbering (``12/1`` is candidate 12's first sample; a
    control, its library profile's name)."""
    return str(trial.target) if trial.target is not None else str(trial.source.get("profile", ""))
