"""``fapreview mesh check``: the mesh check (``quality.py``) over every case an expert may see.

The cases: every archetype profile of the library, every lexicon word's candidates (as
:func:`fapreview.core.generate.generate` makes them), and each FAP alone, each at the centres of
its ranges, at both ends, and (for a FAP alone) at its practical extremes. "Practical" is the FAP
table's practical range (``faps.csv``: Greta's editor range, the only published one; MPEG-4 sets
no limit); a FAP alone is also tried at the archetypes' own ends for it. A fault within the
archetypes' ranges fails the check; faults elsewhere are reported, worst case per FAP, because
there the head shows the FAP at what it can (``limits.py``) and says so.

Also here: :func:`measure_limits`, the range each FAP shows alone without a fault, which
``--write-limits`` stores beside the head (``limits.json``) for the renderer to clamp to.
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from ..core.faps import FAPS
from ..core.generate import Options, Request, generate
from ..core.lexicon import Lexicon
from ..core.library import Library
from ..core.profile import centre, round_half_away
from .limits import LIMITS_FILE
from .quality import Fault, check_values
from .rig import Rig

#: How far past its practical range a FAP alone is measured (the core warns from 1.5 times on).
MEASURE_FACTOR = 1.5
#: Bisection steps of :func:`measure_limits` (the limit is found to 1/2^STEPS of the range).
STEPS = 7
#: The share of the largest clean value that becomes the limit: the FAP's neighbours in a profile
#: (a lid beside a cheek) need some room too.
MARGIN = 0.9


@dataclass(frozen=True)
class Case:
    """One setting of FAP values: ``label`` says what it is; ``archetype`` whether it lies within
    an archetype profile's ranges (a fault there fails the check)."""

    label: str
    values: Mapping[int, int]
    archetype: bool
    alone: int | None = None


@dataclass
class CheckReport:
    """What the check found: per case its faults, per FAP alone its worst case."""

    faults: dict[str, tuple[Fault, ...]] = field(default_factory=dict)
    failed: list[str] = field(default_factory=list)
    worst: dict[int, tuple[str, Fault]] = field(default_factory=dict)
    cases: int = 0

    @property
    def ok(self) -> bool:
        return not self.failed


def settings(faps: Mapping[int, tuple[int, int]]) -> Iterator[tuple[str, dict[int, int]]]:
    """The centres of a profile's ranges, their low ends and their high ends."""
    yield "centres", {f: round_half_away(centre(r)) for f, r in faps.items()}
    yield "low ends", {f: int(r[0]) for f, r in faps.items()}
    yield "high ends", {f: int(r[1]) for f, r in faps.items()}


def cases(rig: Rig, library: Library, lexicon: Lexicon) -> Iterator[Case]:
    """Every case of the check, archetypes first."""
    ends: dict[int, set[int]] = {}
    for profile in library.all_profiles():
        for what, values in settings(profile.faps):
            yield Case(f"{profile.name} {what}", values, True)
        for f, (lo, hi) in profile.faps.items():
            ends.setdefault(f, set()).update((int(lo), int(hi)))
    for term in sorted(lexicon):
        for c in generate(Request(term, options=Options(samples=0)), lexicon, library).candidates:
            for what, values in settings(c.faps):
                yield Case(f"{term} {c.id} {what}", values, False)
    for fap in sorted(rig.supported):
        pr = FAPS[fap].practical_range
        for value in sorted(ends.get(fap, set()) | set(pr or ())):
            if value:
                yield Case(f"FAP {fap} alone = {value}", {fap: value}, False, fap)


def run_check(rig: Rig, library: Library, lexicon: Lexicon) -> CheckReport:
    report = CheckReport()
    for case in cases(rig, library, lexicon):
        report.cases += 1
        found = check_values(rig, case.values)
        if not found:
            continue
        report.faults[case.label] = found
        if case.archetype:
            report.failed.append(case.label)
        if case.alone is not None:
            worst = max(found, key=lambda f: f.count)
            old = report.worst.get(case.alone)
            if old is None or worst.count > old[1].count:
                report.worst[case.alone] = (case.label, worst)
    return report


def measure_limits(rig: Rig) -> dict[int, tuple[int, int]]:
    """For each FAP the head shows, the lowest and highest value it shows alone without a fault
    (with the lips' gap clamps, without any stored limit), searched up to MEASURE_FACTOR times
    its practical range; FAPs without a fault there are left out (no limit)."""
    out: dict[int, tuple[int, int]] = {}
    for fap in sorted(rig.supported):
        pr = FAPS[fap].practical_range
        if not pr:
            continue
        span = max(map(abs, pr))
        tops = [int(round((abs(pr[0]) or span) * MEASURE_FACTOR)), int(round((abs(pr[1]) or span) * MEASURE_FACTOR))]
        found = [_largest_clean(rig, fap, -1, tops[0]), _largest_clean(rig, fap, 1, tops[1])]
        if found != tops:
            kept = [t if f == t else int(MARGIN * f) for f, t in zip(found, tops)]
            out[fap] = (-kept[0], kept[1])
    return out


def _largest_clean(rig: Rig, fap: int, sign: int, top: int) -> int:
    """The largest magnitude in [0, top] at which the FAP alone shows no fault (bisection)."""
    if not check_values(rig, {fap: sign * top}, limit="gaps"):
        return top
    lo, hi = 0, top
    for _ in range(STEPS):
        mid = (lo + hi) // 2
        if mid == lo:
            break
        if check_values(rig, {fap: sign * mid}, limit="gaps"):
            hi = mid
        else:
            lo = mid
    return lo


def write_limits(rig: Rig, path: Path | None = None) -> Path:
    """Measure the limits and store them beside the head (``limits.json``)."""
    path = path or rig.head.path / LIMITS_FILE
    limits = measure_limits(rig)
    doc = {"format": "fapreview head limits 1",
           "how": ("measured by `fapreview mesh check --write-limits`: for each FAP alone, the largest "
                   f"value (each sign, bisection in {STEPS} steps up to {MEASURE_FACTOR:g} times the FAP "
                   "table's practical range) whose pose has no fault of the mesh check "
                   f"(fapreview/face/quality.py), times {MARGIN:g}; FAPs without a fault there have no entry"),
           }
    lines = [f' "{f}": [{lo}, {hi}]' for f, (lo, hi) in sorted(limits.items())]
    text = json.dumps({k: v for k, v in doc.items() if k != "limits"}, indent=1)[:-2]
    path.write_text(text + ',\n "limits": {\n' + ",\n".join(" " + ln for ln in lines) + "\n }\n}\n", "utf-8")
    return path
