"""What the head can show: FAP values turned into the values a pose is drawn with, and why.

Why value clamps and not only vertex guards: where two FAPs ask for contradictory positions (an
outer lip contour past its inner one, a lower lip dropped past the chin), the guards of
``guards.py`` can move the offending arc, but the skin round it, which its FAP's zone moved too,
stays behind and folds. Reducing the FAP itself moves its whole zone less, so the skin keeps its
smooth shape. Each reduction is recorded as a :class:`Clamp` and reported, never silent:

* **vermilion**: each lip's outer contour stays outside its inner one by at least
  ``VERMILION_GAP`` (or half its neutral height); of the two FAPs of a pair (4/51, 8/55, 9/56 for
  the upper lip, 5/52, 10/57, 11/58 for the lower) the ones whose motion closes the gap give way,
  in proportion to how far they close it (anger's AU23 thins the lips to a line instead of
  turning them inside out);
* **chin**: the lower lip's outer contour (8.2, 8.7, 8.8) stays above the chin boss 2.10 by at
  least ``CHIN_KEEP`` of its neutral distance (surprise's wide-open lower lip no longer tears
  down to the chin);
* **head limits**: each FAP alone stays within the range this head was measured to show without a
  fault (``limits.json`` beside the head, written by ``fapreview mesh check --write-limits``).

The lips' motion is measured where the jaw takes each point (open_jaw carries the lower lip).
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ..core.faps import FAPS
from .errors import MeshError
from .mesh import Head
from .rig import Rig
from .zones import JAW_ROTATION

#: The FAPs that move the lips' contours and the chin up or down (those the gap rows may reduce).
LIP_FAPS = (4, 5, 8, 9, 10, 11, 12, 13, 18, 51, 52, 55, 56, 57, 58, 59, 60)
#: The least height (metres) a lip's red keeps between its outer and inner contour.
VERMILION_GAP = 0.0012
#: The share of its neutral distance to the chin boss that the lower lip's outer contour keeps.
CHIN_KEEP = 0.45
#: The share of its neutral height that each row of skin between two such arcs keeps.
ROW_KEEP = 0.2
CHIN_FAP = 18
LIMITS_FILE = "limits.json"


@dataclass(frozen=True)
class Clamp:
    """A FAP drawn at ``shown`` instead of ``asked``, and why."""

    fap: int
    asked: int
    shown: int
    why: str

    def describe(self) -> str:
        return (f"FAP {self.fap} ({FAPS[self.fap].name}) = {self.asked} is past what this head can "
                f"show ({self.why}): drawn as {self.shown}")


@functools.lru_cache(maxsize=8)
def measured_limits(head: Head) -> Mapping[int, tuple[int, int]]:
    """FAP -> (lowest, highest) value this head shows alone without a fault, from the head's
    ``limits.json``; empty for a head without one."""
    path = head.path / LIMITS_FILE
    if not path.is_file():
        return MappingProxyType({})
    try:
        doc = json.loads(path.read_text("utf-8"))
        table = {int(k): (int(v[0]), int(v[1])) for k, v in doc["limits"].items()}
    except (ValueError, KeyError, TypeError, IndexError) as err:
        raise MeshError(f"{path}: not a limits file ({err})") from None
    return MappingProxyType(table)


@dataclass(frozen=True, eq=False)
class GapRows:
    """Pairs of skin vertices whose height difference must stay at least ``keep`` (metres):
    ``above`` over ``below``; ``wa``/``wb`` are their rows of the rig's vertical weights
    (metres per FAP value, one column per rig column)."""

    above: np.ndarray
    below: np.ndarray
    keep: np.ndarray
    gap0: np.ndarray
    wa: np.ndarray  # (p, k)
    wb: np.ndarray
    why: tuple[str, ...]


@functools.lru_cache(maxsize=4)
def gap_rows(rig: Rig) -> GapRows | None:
    """The vermilion pairs (each lip's outer contour outside its inner one, over the whole
    contour) and the chin pairs (the lower lip's outer contour above the chin boss)."""
    head = rig.head
    groups = []
    for g in rig.order_guards:
        if g.name.startswith("vermilion"):
            groups.append((g.upper, g.lower, None, "its lip's outer contour would pass the inner one"))
            groups.append((*_columns(head, g.upper, g.lower), ROW_KEEP, "its lip's red would fold"))
    chin = _chin_pairs(rig)
    if chin is not None:
        groups.append((*chin, CHIN_KEEP, "the lower lip would fold into the chin"))
        groups.append((*_columns(head, *chin), ROW_KEEP, "the skin under the lower lip would fold"))
    if not groups:
        return None
    v = head.vertices
    above = np.concatenate([a for a, _, _, _ in groups])
    below = np.concatenate([b for _, b, _, _ in groups])
    gap0 = v[above, 1] - v[below, 1]
    keep = np.concatenate([np.minimum(VERMILION_GAP, 0.5 * np.maximum(v[a, 1] - v[b, 1], 0.0)) if share is None
                           else share * (v[a, 1] - v[b, 1]) for a, b, share, _ in groups])
    why = tuple(w for a, _, _, w in groups for _ in a)
    wy = rig.weights[1::3]  # (n, k) vertical weights
    scale = rig.units[None, :]
    return GapRows(above, below, keep, gap0, np.asarray(wy[above].todense()) * scale,
                   np.asarray(wy[below].todense()) * scale, why)


def _columns(head: Head, top: np.ndarray, bottom: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Consecutive pairs (upper, lower) of the skin vertices between paired arc vertices, column
    by column (within 0.8 mm in x, on the front of the face): the rows of skin between two arcs
    must keep their order too, not only the arcs."""
    v = head.vertices
    above, below = [], []
    for a, b in zip(top, bottom):
        lo_y, hi_y = sorted((v[a, 1], v[b, 1]))
        z_min = min(v[a, 2], v[b, 2]) - 0.003
        col = np.nonzero((np.abs(v[:, 0] - v[a, 0]) < 0.0008) & (v[:, 1] > lo_y) & (v[:, 1] < hi_y)
                         & (v[:, 2] > z_min))[0]
        chain = [int(a), *col[np.argsort(-v[col, 1])].tolist(), int(b)]
        above += chain[:-1]
        below += chain[1:]
    pairs = np.unique(np.array([above, below]).T, axis=0) if above else np.zeros((0, 2), int)
    return pairs[:, 0], pairs[:, 1]


def _chin_pairs(rig: Rig) -> tuple[np.ndarray, np.ndarray] | None:
    """The lower lip's outer contour (between the inner corners) over the chin boss row: for
    each of its vertices the skin vertex nearest straight below it at 2.10's height."""
    head = rig.head
    if "2.10" not in head.points:
        return None
    lower = next((g.lower for g in rig.order_guards if g.name == "vermilion_lower"), None)
    if lower is None:
        return None
    v = head.vertices
    p = head.point("2.10")
    front = np.nonzero((np.abs(v[:, 1] - p[1]) < 0.003) & (v[:, 2] > p[2] - 0.012))[0]
    below = np.array([front[np.argmin(np.abs(v[front, 0] - v[k, 0]) + 0.2 * np.abs(v[front, 1] - p[1]))]
                      for k in lower])
    return np.asarray(lower), below


@functools.lru_cache(maxsize=4)
def lip_room(head: Head) -> Mapping[int, int]:
    """How far back (in FAP values of push_b_lip 16, push_t_lip 17) each lip's midline point can
    go before its inner wall meets the teeth behind it (0.5 mm short of them)."""
    out = {}
    for fap, fp, arch in ((17, "2.2", "upper"), (16, "2.3", "lower")):
        if fp not in head.points or arch not in head.teeth:
            continue
        p = head.point(fp)
        t = head.teeth[arch].vertices
        near = t[np.abs(t[:, 0]) < 0.004]
        room = max(0.0, p[2] - float(near[:, 2].max()) - 0.0005)
        out[fap] = int(room / head.fapu0.unit(fap))
    return MappingProxyType(out)


def _carry(rig: Rig, idx: np.ndarray, open_jaw: int) -> np.ndarray:
    """How far (metres, up positive) open_jaw takes each of the vertices ``idx``."""
    head = rig.head
    if not open_jaw or rig.jaw is None or "jaw" not in head.pivots:
        return np.zeros(len(idx))
    from .pose import jaw_angle, rot_x

    joint = head.pivots["jaw"]
    p = head.vertices[idx]
    theta = jaw_angle(head, open_jaw * head.fapu0.unit(JAW_ROTATION))
    moved = (p - joint) @ rot_x(theta).T + joint
    return rig.jaw[idx] * (moved - p)[:, 1]


def effective_values(rig: Rig, values: Mapping[int, int], *, head_limits: bool = True
                     ) -> tuple[dict[int, int], tuple[Clamp, ...]]:
    """The values to draw and the clamps that made them (none: the values as asked)."""
    head = rig.head
    vals = dict(values)
    why: dict[int, str] = {}
    limits = measured_limits(head) if head_limits else {}
    for fap, value in list(vals.items()):
        if fap in limits and value:
            lo, hi = limits[fap]
            shown = min(max(value, lo), hi)
            if shown != value:
                vals[fap] = shown
                why[fap] = f"alone it shows {lo}..{hi} without a fault"
    rows = gap_rows(rig)
    if rows is not None and any(vals.get(f) for f in LIP_FAPS):
        _keep_gaps(rig, rows, vals, why)
    for fap, room in lip_room(head).items():
        if vals.get(fap, 0) < -room:
            vals[fap] = -room
            why.setdefault(fap, "the lip would be pushed back through the teeth")
    clamps = tuple(Clamp(f, values[f], vals[f], why[f]) for f in sorted(why) if vals[f] != values[f])
    return vals, clamps


def _keep_gaps(rig: Rig, rows: GapRows, vals: dict[int, int], why: dict[int, str]) -> None:
    """Scale down the FAPs that close a gap below its least (in proportion to how much each
    closes it), over a few passes, since reducing one FAP changes the other gaps."""
    cols = np.array([rig.column_of.get(f, -1) for f in LIP_FAPS])
    present = cols >= 0
    faps = np.array(LIP_FAPS)[present]
    cols = cols[present]
    carry = _carry(rig, rows.above, vals.get(JAW_ROTATION, 0)) - _carry(rig, rows.below, vals.get(JAW_ROTATION, 0))
    factor = np.ones(len(faps))
    base = np.array([vals.get(int(f), 0) for f in faps], float)
    for _ in range(4):
        delta = (rows.wa[:, cols] - rows.wb[:, cols]) * (base * factor)[None, :]  # (p, f)
        gap = rows.gap0 + carry + delta.sum(1)
        short = rows.keep - gap
        closing = np.minimum(delta, 0.0)
        total = -closing.sum(1)
        bad = np.nonzero((short > 1e-6) & (total > 1e-9))[0]
        if not len(bad):
            break
        keep = np.clip(1.0 - short[bad] / total[bad], 0.0, 1.0)
        for j in range(len(faps)):
            hit = closing[bad, j] < 0
            if hit.any():
                k = int(np.argmin(np.where(hit, keep, 2.0)))
                if keep[k] < 1.0:
                    factor[j] *= keep[k]
                    why.setdefault(int(faps[j]), rows.why[bad[k]])
    for f, b, fac in zip(faps, base, factor):
        if fac < 1.0:
            vals[int(f)] = int(math.trunc(b * fac))
