"""The FAP table's rows: each FAP's range, the sampled value beside what the head draws of it
(reduced rows marked, and why), the rule that made it and its whole trace in words, and why this
head cannot show it when it cannot.

Experts judge a candidate better when they can see why a brow is up; the rows are computed here,
without Qt, so the table widget only puts text into cells.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from ...core.faps import FAPS
from ...core.profile import centre_value
from ...core.rules import TraceEntry
from .drawn_faces import DrawnFace
from .ports import CandidateItem, SampleItem


@dataclass(frozen=True)
class FapRow:
    """One line of the FAP table; ``not_shown`` says why the head cannot show the FAP ("" when it
    can), so the table marks it rather than hiding it."""

    fap: int
    name: str
    lo: int
    hi: int
    value: int | None
    rule: str
    detail: str
    not_shown: str = ""
    #: the value the face asks the head for (the sample's, or the range centre without one)
    asked: int | None = None
    #: what the head draws of it (None while not known), how the two stand ("as asked", "less",
    #: "more", "filled", "not shown"; "" while not known) and the face's reasons
    drawn: int | None = None
    change: str = ""
    why: str = ""

    @property
    def reduced(self) -> bool:
        """Drawn other than asked: the table marks the row and says why."""
        return self.change not in ("", "as asked")


def trace_detail(entry: TraceEntry | None) -> str:
    """The trace of one FAP in words, for the table's tooltip."""
    if entry is None:
        return "no trace recorded"
    parts = [entry.rule]
    ins = [f"X{i + 1} = {list(x)}" for i, x in enumerate(entry.inputs) if x is not None]
    if ins:
        parts.append(", ".join(ins))
    for name, pair in (("r", entry.r), ("w", entry.w)):
        vals = [f"{name}{i + 1} = {v:.3f}" for i, v in enumerate(pair) if v is not None]
        if vals:
            parts.append(", ".join(vals))
    if entry.raw is not None:
        parts.append(f"raw [{entry.raw[0]:.2f}, {entry.raw[1]:.2f}]")
    parts.extend(entry.notes)
    return "; ".join(parts)


def fap_rows(candidate: CandidateItem, sample: SampleItem | None,
             cannot_show: Mapping[int, str] | None = None,
             drawn: DrawnFace | None = None) -> list[FapRow]:
    """The FAP table of a candidate (and the values of one of its samples), with what the head
    draws of each FAP when ``drawn`` (the face's drawing of the values on screen) is known."""
    cannot_show = cannot_show or {}
    rows = []
    for fap, (lo, hi) in sorted(candidate.faps.items()):
        entry = candidate.trace.get(fap)
        value = None if sample is None else sample.values.get(fap)
        asked = value if sample is not None else centre_value((lo, hi))
        found = None if drawn is None else drawn.faps.get(fap)
        if drawn is None:
            seen: tuple[int | None, str, str] = (None, "", "")
        elif found is None:  # a drawing names every FAP asked: this one was asked 0, drawn 0
            seen = (asked, "as asked", "")
        else:
            seen = (found.drawn, found.change, found.why)
        rows.append(FapRow(fap, FAPS[fap].name, lo, hi, value,
                           entry.rule if entry is not None else "", trace_detail(entry),
                           cannot_show.get(fap, ""), asked, *seen))
    return rows
