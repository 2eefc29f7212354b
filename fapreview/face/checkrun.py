"""``fapreview mesh check``: the mesh check (``quality.py``) and what the head draws (``drawn.py``)
over every case an expert may see.

The cases: every archetype profile of the library, every lexicon word's candidates (as
:func:`fapreview.core.generate.generate` makes them), and each FAP alone, each at the centres of
its ranges, at both ends, and (for a FAP alone) at its practical extremes. "Practical" is the FAP
table's practical range (``faps.csv``: Greta's editor range, the only published one; MPEG-4 sets
no limit); a FAP alone is also tried at the archetypes' own ends for it.

An archetype's case fails when the drawn face has a fault, when a FAP is drawn at less than
:data:`CENTRE_SHARE` of its value at the range centres (:data:`END_SHARE` at the ends), or when a
left and a right FAP asked alike are drawn more than :data:`PAIR_TOLERANCE` apart: the expert
must judge the profile, not what the head made of it. Elsewhere the head draws what it can and
says so; the check reports the worst case per FAP alone.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

import numpy as np

from ..core.faps import FAPS, LEFT_RIGHT
from ..core.generate import Options, Request, generate
from ..core.lexicon import Lexicon
from ..core.library import Library
from ..core.profile import centre_values
from .drawn import Drawing, draw
from .quality import Fault, check_pose
from .rig import Rig

#: The least share of its value a FAP of an archetype must be drawn at: at the range centres,
#: and at the ranges' ends; and how far apart (a share of the larger) a left and a right FAP
#: asked alike may be drawn.
CENTRE_SHARE = 0.9
END_SHARE = 0.75
PAIR_TOLERANCE = 0.05


@dataclass(frozen=True)
class Case:
    """One setting of FAP values: ``label`` says what it is; ``archetype`` whether it lies within
    an archetype profile's ranges (then ``share`` is the least share of each value it must be
    drawn at)."""

    label: str
    values: Mapping[int, int]
    archetype: bool
    alone: int | None = None
    share: float = 0.0


@dataclass
class CheckReport:
    """What the check found: per case its faults and what was drawn, per failed archetype case
    why, per FAP alone its most reduced case."""

    faults: dict[str, tuple[Fault, ...]] = field(default_factory=dict)
    failed: list[str] = field(default_factory=list)
    #: per failed case, why (a fault, a FAP drawn below its share, a pair drawn apart)
    reasons: dict[str, list[str]] = field(default_factory=dict)
    #: per archetype case what the head drew
    drawings: dict[str, Drawing] = field(default_factory=dict)
    #: per FAP alone: the case it was drawn least in, as (label, asked, drawn)
    alone: dict[int, tuple[str, int, int]] = field(default_factory=dict)
    cases: int = 0
    renders: int = 0

    @property
    def ok(self) -> bool:
        return not self.failed


def settings(faps: Mapping[int, tuple[int, int]]) -> Iterator[tuple[str, dict[int, int], float]]:
    """The centres of a profile's ranges, their low ends and their high ends, each with the least
    share of its values an archetype must be drawn at there."""
    yield "centres", centre_values(faps), CENTRE_SHARE
    yield "low ends", {f: int(r[0]) for f, r in faps.items()}, END_SHARE
    yield "high ends", {f: int(r[1]) for f, r in faps.items()}, END_SHARE


def cases(rig: Rig, library: Library, lexicon: Lexicon) -> Iterator[Case]:
    """Every case of the check, archetypes first."""
    ends: dict[int, set[int]] = {}
    for profile in library.all_profiles():
        for what, values, share in settings(profile.faps):
            yield Case(f"{profile.name} {what}", values, True, share=share)
        for f, (lo, hi) in profile.faps.items():
            ends.setdefault(f, set()).update((int(lo), int(hi)))
    for term in sorted(lexicon):
        for c in generate(Request(term, options=Options(samples=0)), lexicon, library).candidates:
            for what, values, _ in settings(c.faps):
                yield Case(f"{term} {c.id} {what}", values, False)
    for fap in sorted(rig.supported):
        pr = FAPS[fap].practical_range
        for value in sorted(ends.get(fap, set()) | set(pr or ())):
            if value:
                yield Case(f"FAP {fap} alone = {value}", {fap: value}, False, fap)


def run_check(rig: Rig, library: Library, lexicon: Lexicon, service=None) -> CheckReport:
    """The geometry checks and the drawn values over every case, and with a render ``service``
    the background masks of the archetype cases."""
    report = CheckReport()
    archetypes = []
    for case in cases(rig, library, lexicon):
        report.cases += 1
        pose, drawing = draw(rig, case.values)
        if case.archetype:
            archetypes.append(case)
            report.drawings[case.label] = drawing
            problems = shortfalls(drawing, case.share)
            if problems:
                report.failed.append(case.label)
                report.reasons[case.label] = problems
        if case.alone is not None:
            got = drawing.faps[case.alone]
            old = report.alone.get(case.alone)
            if got.reduced and (old is None or abs(got.share) < abs(old[2] / old[1])):
                report.alone[case.alone] = (case.label, got.asked, got.drawn)
        if drawing.faults:
            report.faults[case.label] = check_pose(rig, pose)
    if service is not None:
        report.renders = check_backgrounds(service, report, archetypes, str(rig.head.path))
    return report


def shortfalls(drawing: Drawing, share: float) -> list[str]:
    """What keeps a drawn archetype from being the profile judged: faults left, FAPs drawn below
    ``share`` of their value, left and right FAPs asked alike and drawn apart."""
    out = [f"artefact: {f}" for f in drawing.faults]
    for d in drawing.faps.values():
        if d.asked and d.shown and d.share < share:
            out.append(f"FAP {d.fap} drawn {d.drawn} of {d.asked} ({d.share:.1%} < {share:.0%})")
    for left, right in LEFT_RIGHT:
        a, b = drawing.faps.get(left), drawing.faps.get(right)
        if a is None or b is None or not a.asked or a.asked != b.asked:
            continue
        if abs(a.drawn - b.drawn) > PAIR_TOLERANCE * max(abs(a.drawn), abs(b.drawn)):
            out.append(f"FAPs {left}/{right} asked {a.asked} each, drawn {a.drawn}/{b.drawn}")
    return out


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
                report.reasons.setdefault(case.label, []).append(f"artefact: {fault.describe()}")
    return n
