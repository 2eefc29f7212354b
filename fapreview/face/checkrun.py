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

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core.datafile import dumps
from ..core.faps import FAPS
from ..core.generate import Options, Request, generate
from ..core.lexicon import Lexicon
from ..core.library import Library
from ..core.profile import centre_values
from .limits import LIMITS_FILE
from .pose import deform
from .quality import Fault, check_pose, check_values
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
    renders: int = 0
    #: per FAP alone: the largest clamp the head made (asked, shown), beyond its measured range
    clamped: dict[int, tuple[int, int]] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return not self.failed


def settings(faps: Mapping[int, tuple[int, int]]) -> Iterator[tuple[str, dict[int, int]]]:
    """The centres of a profile's ranges, their low ends and their high ends."""
    yield "centres", centre_values(faps)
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


def run_check(rig: Rig, library: Library, lexicon: Lexicon, service=None) -> CheckReport:
    """The geometry checks over every case, and with a render ``service`` the background masks
    of the archetype cases."""
    report = CheckReport()
    archetypes = []
    for case in cases(rig, library, lexicon):
        report.cases += 1
        if case.archetype:
            archetypes.append(case)
        pose = deform(rig, case.values, warn=False)
        if case.alone is not None:
            for c in pose.clamps:
                if c.fap == case.alone and abs(c.asked) > abs(report.clamped.get(c.fap, (0, 0))[0]):
                    report.clamped[c.fap] = (c.asked, c.shown)
        found = check_pose(rig, pose)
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
    if service is not None:
        report.renders = check_backgrounds(service, report, archetypes, str(rig.head.path))
    return report


#: Size (pixels) and views of the masks the background check renders, and how many more pixels
#: of background than the neutral face shows count as a hole: a torn triangle of the size the
#: artefacts had shows as tens of pixels at 128 px; single pixels come from the hairline gaps
#: between a lid and its eyeball, or between two teeth, through which the inside of the head
#: (whose back faces the renderer culls) is seen.
MASK_SIZE = 128
MASK_VIEWS = ("front", "three-quarter")
MASK_TOLERANCE = 2


def background_holes(image: np.ndarray) -> int:
    """Pixels of the background colour that the head's silhouette encloses (not connected to
    the image's border): background seen through the face, where a torn or culled triangle is."""
    from scipy import ndimage

    from .render import BACKGROUND

    bg = np.abs(image.astype(int) - np.round(np.asarray(BACKGROUND) * 255)).max(2) <= 3
    labels, _ = ndimage.label(bg)
    border = np.unique(np.r_[labels[0], labels[-1], labels[:, 0], labels[:, -1]])
    return int((bg & ~np.isin(labels, border)).sum())


def check_backgrounds(service, report: CheckReport, archetype_cases: list[Case], mesh_dir: str | None = None
                      ) -> int:
    """Render each archetype case's mask in both views; a case whose face lets more background
    through than the neutral face's does is a fault. Returns the number of renders."""
    from .render import RenderRequest

    base = {view: background_holes(service.render(RenderRequest(size=MASK_SIZE, view=view,
                                                                mesh_dir=mesh_dir, wrinkles=False)).image)
            for view in MASK_VIEWS}
    n = len(MASK_VIEWS)
    for case in archetype_cases:
        for view in MASK_VIEWS:
            img = service.render(RenderRequest.of(case.values, size=MASK_SIZE, view=view, mesh_dir=mesh_dir,
                                                  wrinkles=False)).image
            n += 1
            extra = background_holes(img) - base[view]
            if extra > MASK_TOLERANCE:
                fault = Fault("background through the face", extra, float(extra), view)
                report.faults[case.label] = report.faults.get(case.label, ()) + (fault,)
                if case.label not in report.failed:
                    report.failed.append(case.label)
    return n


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
            kept = [t if f == t else int(MARGIN * f) for f, t in zip(found, tops, strict=True)]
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
           "limits": {str(f): [lo, hi] for f, (lo, hi) in limits.items()}}
    path.write_text(dumps(doc), "utf-8")
    return path
