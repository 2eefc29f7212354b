"""What a head draws for FAP values, FAP by FAP, and why each reduction: the face's promise to the
expert that the face on screen is the profile being judged, or says plainly where it is not.

Why a module of its own, without rendering: the command line must say before a request is stored
that the head will reduce some of its values, the app's FAP table shows asked and drawn values side
by side, and the renderer draws exactly these values; all three ask :func:`drawing` (or
:func:`draw`, which also gives the pose), so they cannot disagree. It costs one deformation and one
mesh check (a few milliseconds), a few more where FAPs must be reduced.

How the drawn values are found, in order:

1. **Filled neighbours** (:mod:`fapreview.face.fill`): a lip's middle FAP given without the two
   FAPs beside it moves those points too, by the share MakeHuman's sculpted lip shapes give them
   (a lone 5 would make a V of the lower lip); the filled FAPs are listed, asked 0.
2. **Geometric limits** (:mod:`fapreview.face.limits`): values that would turn a lip inside out,
   push the lower lip into the chin, the brow into the lid or a lip through the teeth are reduced,
   the FAPs that close the gap in proportion to how much they close it.
3. **The mesh check** (:mod:`fapreview.face.quality`): if the pose still has a fault (folded or
   torn skin, an eyeball out of its socket, teeth outside the face), the FAPs that move the skin
   where the fault is are scaled down together, as little as keeps the check clean (bisection),
   and the others are left as they are.

Every reduction names its FAP, the value asked, the value drawn and the reason.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

import numpy as np

from ..core.faps import FAPS, MIRROR
from ..core.values import FapValues, as_dict, check_values
from .fill import fill_neighbours
from .mesh import Head, load_head
from .pose import Pose, deform
from .quality import Fault, check_pose
from .rig import Rig, build_rig
from .zones import EYE_ROTATIONS, EYE_THRUST, JAW_ROTATION, ZONES

#: Bisection steps when FAPs must be scaled down to keep the mesh check clean (1/64 of a value).
BACKOFF_STEPS = 6
#: A FAP takes part in a fault when its zone moves the fault's skin by at least this share of its
#: own largest weight there.
INVOLVED = 0.1

#: How a FAP's drawn value stands to its asked one (:attr:`DrawnFap.change`).
Change = Literal["as asked", "less", "more", "filled", "not shown"]


@dataclass(frozen=True)
class DrawnFap:
    """One FAP as asked and as the head draws it; ``why`` says why each reduction was made
    (empty when ``drawn == asked``)."""

    fap: int
    asked: int
    drawn: int
    why: tuple[str, ...] = ()
    #: False for a FAP this head cannot show at all (pupils, ears: ``why`` says which)
    shown: bool = True

    @property
    def reduced(self) -> bool:
        """Drawn at another value than asked (less, filled, or not at all)."""
        return self.drawn != self.asked

    @property
    def share(self) -> float:
        """drawn / asked (1.0 for a FAP asked 0)."""
        return 1.0 if self.asked == 0 else self.drawn / self.asked

    @property
    def change(self) -> Change:
        """``as asked``; ``less`` (toward 0, or past it: the head reduced it); ``more`` (a guard
        pushed it further); ``filled`` (not asked, drawn because a neighbour was); ``not shown``
        (this head has no part that shows it)."""
        if not self.shown:
            return "not shown"
        if self.drawn == self.asked:
            return "as asked"
        if self.asked == 0:
            return "filled"
        return "more" if self.drawn * self.asked > 0 and abs(self.drawn) > abs(self.asked) else "less"

    @property
    def short(self) -> bool:
        """Asked and drawn less than asked, or not at all: what a request must be told."""
        return self.change in ("less", "not shown")

    def describe(self) -> str:
        """One line for a warning: what was asked, what is drawn and why."""
        name, why = FAPS[self.fap].name, "; ".join(self.why)
        if self.asked == 0:
            return f"FAP {self.fap} ({name}) is drawn as {self.drawn} though not asked ({why})"
        if self.drawn * self.asked > 0 and abs(self.drawn) > abs(self.asked):
            return f"FAP {self.fap} ({name}) = {self.asked} is drawn as {self.drawn} ({why})"
        return f"FAP {self.fap} ({name}) = {self.asked} is past what this head can show ({why}): drawn as {self.drawn}"


@dataclass(frozen=True)
class Drawing:
    """What a head draws for a set of FAP values: per FAP (every FAP asked non-zero, and every FAP
    the head draws though it was not asked) its :class:`DrawnFap`; ``faults`` names what the
    drawn face still shows wrong (normally nothing)."""

    faps: Mapping[int, DrawnFap]
    faults: tuple[str, ...] = ()

    @property
    def values(self) -> dict[int, int]:
        """The values drawn, by FAP (zeros left out)."""
        return {f: d.drawn for f, d in self.faps.items() if d.drawn}

    @property
    def asked(self) -> dict[int, int]:
        return {f: d.asked for f, d in self.faps.items() if d.asked}

    @property
    def reduced(self) -> tuple[DrawnFap, ...]:
        """The FAPs drawn at another value than asked (less, more, filled, not shown), by FAP."""
        return tuple(d for d in self.faps.values() if d.reduced)

    @property
    def short(self) -> tuple[DrawnFap, ...]:
        """The FAPs asked that are drawn less than asked or not at all, by FAP number."""
        return tuple(d for d in self.faps.values() if d.short)

    @property
    def not_shown(self) -> dict[int, str]:
        """FAP -> why, for the FAPs asked that this head cannot show at all."""
        return {d.fap: "; ".join(d.why) for d in self.faps.values() if not d.shown}

    def warnings(self) -> tuple[str, ...]:
        """One line per FAP drawn at another value than asked (those the head cannot show at
        all are :attr:`not_shown`), then one per fault left."""
        return tuple(d.describe() for d in self.reduced if d.shown) + tuple(
            f"the face shows an artefact here: {f}" for f in self.faults)


def drawing(values: FapValues, head: Head | None = None) -> Drawing:
    """What ``head`` (the default head if None) draws for ``values``, without rendering.

    >>> d = drawing({41: 300, 42: 300, 3: 200})                      # doctest: +SKIP
    >>> [(f.fap, f.asked, f.drawn) for f in d.reduced]                 # doctest: +SKIP
    """
    return draw(build_rig(head if head is not None else load_head()), values)[1]


def draw(rig: Rig, values: FapValues) -> tuple[Pose, Drawing]:
    """The pose the renderer draws for ``values`` and what it is, FAP by FAP (module docstring).
    Absurd values raise :class:`~fapreview.core.errors.FapValueError` as the core's check does."""
    asked = {f: int(v) for f, v in as_dict(values).items() if v}
    check_values(asked)
    why: dict[int, list[str]] = {}
    filled, notes = fill_neighbours(asked)
    for fap, note in notes.items():
        why.setdefault(fap, []).append(note)
    pose = deform(rig, filled, warn=False)
    for c in pose.clamps:
        why.setdefault(c.fap, []).append(c.why)
    faults = check_pose(rig, pose)
    if faults:
        pose, faults = _back_off(rig, pose, faults, why)
    drawn_values = dict(pose.drawn)
    _pushed(rig, pose, drawn_values, why)
    for fap, reason in rig.unsupported.items():
        if asked.get(fap):
            why[fap] = [reason]
    drawn = {f: (0 if f in rig.unsupported else int(v)) for f, v in drawn_values.items()}
    faps = {}
    for fap in sorted(set(asked) | {f for f, v in drawn.items() if v}):
        a, d = asked.get(fap, 0), drawn.get(fap, 0)
        faps[fap] = DrawnFap(fap, a, d, tuple(dict.fromkeys(why.get(fap, []))) if a != d else (),
                             fap not in rig.unsupported)
    return pose, Drawing(MappingProxyType(faps), tuple(f.describe() for f in faults))


#: A push of a guard smaller than this (metres) is not reported as a change of its FAP.
PUSH_SHOWN = 0.0001
#: Which guard moves a feature point of which group, for the reason of a pushed FAP.
GUARDS = {"2": "the other lip pushed it (the lips may not cross)", "8": "its lip's other contour pushed it "
          "(a lip may not turn inside out)", "3": "the other lid pushed it, or the eyeball kept it off"}


def _pushed(rig: Rig, pose: Pose, drawn: dict[int, int], why: dict[int, list[str]]) -> None:
    """Where the guards moved a FAP's feature point (one lip pressed against the other pushes it),
    the FAP is drawn where its point is: its value plus the push along its axis."""
    for fap, zone in ZONES.items():
        shift = pose.guard_shift.get(zone.fp)
        if shift is None or fap not in rig.column_of:
            continue
        push = float(shift @ np.asarray(FAPS[fap].axis, float))
        extra = round(push / rig.head.fapu0.unit(fap))
        if extra and abs(push) >= PUSH_SHOWN:
            drawn[fap] = drawn.get(fap, 0) + extra
            why.setdefault(fap, []).append(GUARDS.get(zone.fp.split(".")[0], "a guard moved its point"))


def involved_faps(rig: Rig, fault: Fault, values: Mapping[int, int]) -> set[int]:
    """The FAPs of ``values`` that move the skin where ``fault`` is (and the rigid parts it is
    about: the jaw for the lower face, the eyeballs for an eye's fault)."""
    out: set[int] = set()
    if fault.vertices:
        idx = np.asarray(fault.vertices)
        rows = np.r_[3 * idx, 3 * idx + 1, 3 * idx + 2]
        block = abs(rig.weights[rows]).max(axis=0).toarray().ravel()
        peak = np.maximum(abs(rig.weights).max(axis=0).toarray().ravel(), 1e-12)
        for j in np.nonzero(block > INVOLVED * peak)[0]:
            out.add(rig.columns[j])
        if rig.jaw is not None and float(rig.jaw[idx].max()) > INVOLVED:
            out.add(JAW_ROTATION)
    if fault.kind in ("eyeball out of its socket", "iris outside the eye opening"):
        side = "left" if fault.near == "3.5" else "right"
        out |= {f for f, (s, _) in EYE_ROTATIONS.items() if s == side}
        out |= {f for f, s in EYE_THRUST.items() if s == side}
    return {f for f in out if values.get(f)}


def _back_off(rig: Rig, pose: Pose, faults: tuple[Fault, ...], why: dict[int, list[str]]
              ) -> tuple[Pose, tuple[Fault, ...]]:
    """Scale the FAPs that take part in the faults down together, as little as keeps the mesh
    check clean; all FAPs if that is not enough; the first pose if nothing is."""
    base = dict(pose.drawn)
    involved: set[int] = set()
    for fault in faults:
        involved |= involved_faps(rig, fault, base)
    # a fault on one side reduces the FAPs of both sides alike: a symmetric request stays symmetric
    involved |= {MIRROR[f] for f in involved if f in MIRROR and base.get(MIRROR[f])}
    for group in (involved, set(base)):
        if not group:
            continue
        factor, best = _bisect(rig, base, group)
        if best is not None:
            reason = (f"with {_names(group - {0})} it would show {faults[0].kind} near {faults[0].near}: "
                      f"drawn at {factor:.0%}")
            for fap in group:
                if best.drawn.get(fap, 0) != base.get(fap, 0):
                    why.setdefault(fap, []).append(reason)
            for c in best.clamps:
                why.setdefault(c.fap, []).append(c.why)
            return best, ()
    return pose, faults


def _bisect(rig: Rig, base: Mapping[int, int], group: set[int]) -> tuple[float, Pose | None]:
    """The largest factor (to 1/2^BACKOFF_STEPS) for the FAPs of ``group`` at which the pose has
    no fault, and that pose (None if even 0 has one)."""

    def trial(k: float) -> Pose:
        return deform(rig, {f: (math.trunc(v * k) if f in group else v) for f, v in base.items()},
                      warn=False)

    lo, hi, best = 0.0, 1.0, None
    for _ in range(BACKOFF_STEPS):
        mid = (lo + hi) / 2
        pose = trial(mid)
        if check_pose(rig, pose):
            hi = mid
        else:
            lo, best = mid, pose
    if best is None:
        pose = trial(0.0)
        best = None if check_pose(rig, pose) else pose
    return lo, best


def _names(faps: set[int]) -> str:
    listed = sorted(faps)
    return "FAP " + ", ".join(str(f) for f in listed) if len(listed) < 2 else \
        "FAPs " + ", ".join(str(f) for f in listed)


__all__ = ["Change", "Drawing", "DrawnFap", "draw", "drawing", "involved_faps"]
