"""What of a review can be exported, and what must be left out with a warning, so that one stored
value never blocks the export of the rest.

A store holds what earlier fapreviews wrote: a candidate whose range or sample is beyond today's
FAP bound (no player file or library may hold it), a request outside today's input bounds (its
candidates are fine), a verdict whose time spent is not a finite number (``--seconds inf``, before
it was refused), or a row that cannot be read at all. The export takes every candidate it can,
leaves out those it cannot with a warning that names each one, and writes the rest.
"""

from __future__ import annotations

import math
from dataclasses import replace

from ..core.review_terms import MAX_SECONDS
from .policy import Policy
from .records import CandidateDetail, VerdictRow
from .store import Store


def exportable(store: Store, policy: Policy) -> tuple[list[CandidateDetail], list[str]]:
    """The candidates the export may write (read in one snapshot) and the warnings for what it
    leaves out or changes: unreadable candidates, candidates outside today's bounds, verdict
    times that no JSON can hold, requests outside today's bounds (exported as stored)."""
    unreadable: list[str] = []
    details = store.candidate_details(policy=policy, unreadable=unreadable)
    warnings = [f"{why}; it is not exported" for why in unreadable]
    out: list[CandidateDetail] = []
    noted_requests: set[int] = set()
    for detail in details:
        wanted = detail.row.status == "approved" or any(s.status == "approved" for s in detail.samples)
        if not wanted:
            out.append(detail)
            continue
        if detail.notes:
            more = f" (and {len(detail.notes) - 1} more)" if len(detail.notes) > 1 else ""
            warnings.append(f"candidate {detail.row.id} ({detail.row.key}) is approved but not "
                            f"exported: {detail.notes[0]}{more}")
            continue
        request = detail.request
        if request.notes and request.id not in noted_requests:
            noted_requests.add(request.id)
            warnings.append(f"{request.notes[0]}; its approved candidates are exported as stored")
        out.append(_finite_times(detail, warnings))
    return out, warnings


def usable_seconds(seconds: float | None) -> bool:
    """A time spent that the log takes today (none, or 0 to a day)."""
    return seconds is None or (isinstance(seconds, (int, float)) and math.isfinite(seconds)
                               and 0 <= seconds <= MAX_SECONDS)


def _finite_times(detail: CandidateDetail, warnings: list[str]) -> CandidateDetail:
    """``detail`` with each verdict's time spent that is not a usable number dropped (the verdict
    itself is kept: it was given, only its clock is wrong), a warning for each."""
    bad = [v for v in detail.history if not usable_seconds(v.seconds)]
    if not bad:
        return detail
    for v in bad:
        warnings.append(f"verdict #{v.id} ({v.reviewer} {v.verdict or v.action} {v.target}) has a "
                        f"time spent of {v.seconds!r} s, which is not a usable number; it is "
                        "exported without its time")
    return replace(detail, history=tuple(_without_time(v) for v in detail.history))


def _without_time(v: VerdictRow) -> VerdictRow:
    return v if usable_seconds(v.seconds) else replace(v, seconds=None)
