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
from .guards import VERMILION_GAP
from .mesh import Head
from .rig import Rig
from .zones import JAW_ROTATION

#: The FAPs that move the lips' contours, the chin, the upper lids and the brows (those the gap
#: rows may reduce).
GAP_FAPS = (4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 18, 19, 20, 31, 32, 33, 34, 35, 36, 51, 52, 53, 54, 55, 56,
            57, 58, 59, 60)
#: The share of its neutral distance to the chin boss that the lower lip's outer contour keeps.
CHIN_KEEP = 0.45
#: The share of its neutral distance to the upper lid's margin that the brow line keeps.
BROW_KEEP = 0.35
#: The share of its neutral height that each row of skin between two such arcs keeps.
ROW_KEEP = 0.05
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
    """Pairs of skin vertices whose difference along ``axis`` (1: height, 0: x) must stay at
    least ``keep`` (metres): ``above`` beyond ``below``; ``wa``/``wb`` are their rows of the rig's
    weights along that axis (metres per FAP value, one column per rig column)."""

    above: np.ndarray
    below: np.ndarray
    keep: np.ndarray
    gap0: np.ndarray
    wa: np.ndarray  # (p, k)
    wb: np.ndarray
    why: tuple[str, ...]
    axis: int = 1


#: Rows that must keep a gap: (upper vertices, lower vertices, the share of today's gap to keep
#: (None: the vermilion's least), why a fault is one).
GapGroup = tuple[np.ndarray, np.ndarray, float | None, str]


@functools.lru_cache(maxsize=4)
def gap_rows(rig: Rig) -> tuple[GapRows, ...]:
    """The vertical pairs (each lip's outer contour outside its inner one, the lower lip above the
    chin boss, the rows of skin between) and the horizontal ones (each inner lip corner inside
    its outer corner)."""
    vertical = _vertical_groups(rig)
    horizontal = _corner_groups(rig.head)
    return tuple(r for r in (_rows(rig, vertical, 1), _rows(rig, horizontal, 0)) if r is not None)


def _vertical_groups(rig: Rig) -> list[GapGroup]:
    head = rig.head
    groups: list[GapGroup] = []
    for g in rig.order_guards:
        if g.name.startswith("vermilion"):
            groups.append((g.upper, g.lower, None, "its lip's outer contour would pass the inner one"))
            groups.append((*_columns(head, g.upper, g.lower), ROW_KEEP, "its lip's red would fold"))
    chin = _chin_pairs(rig)
    if chin is not None:
        groups.append((*chin, CHIN_KEEP, "the lower lip would fold into the chin"))
        groups.append((*_columns(head, *chin), ROW_KEEP, "the skin under the lower lip would fold"))
    for side in ("left", "right"):
        brow = _brow_pairs(head, side)
        if brow is not None:
            groups.append((*brow, BROW_KEEP, "the brow would fold into the upper lid"))
            groups.append((*_columns(head, *brow), ROW_KEEP, "the skin between brow and lid would fold"))
    return groups


def _brow_pairs(head: Head, side: str) -> tuple[np.ndarray, np.ndarray] | None:
    """The upper lid's margin under the brow line (4.1-4.3-4.5): for each margin vertex the skin
    vertex nearest the brow line straight above it."""
    from .regions import contact_arc

    names = ("4.1", "4.3", "4.5") if side == "left" else ("4.2", "4.4", "4.6")
    margin = contact_arc(head, f"lid_margin_{side}", +1.0)
    if margin is None or not all(n in head.points for n in names):
        return None
    v = head.vertices
    pts = np.array([head.point(n) for n in names])
    order = np.argsort(pts[:, 0])
    front = np.nonzero(v[:, 2] > pts[:, 2].min() - 0.012)[0]
    above = []
    for k in margin:
        y = np.interp(v[k, 0], pts[order, 0], pts[order, 1])
        d = np.abs(v[front, 0] - v[k, 0]) + np.abs(v[front, 1] - y)
        above.append(int(front[np.argmin(d)]))
    return np.array(above), np.asarray(margin)


def _corner_groups(head: Head) -> list[GapGroup]:
    """Each inner lip corner (2.4, 2.5) stays inside its outer one (8.3, 8.4), and so does the
    skin between them."""
    groups: list[GapGroup] = []
    for inner, outer, sign in (("2.4", "8.3", 1), ("2.5", "8.4", -1)):
        if inner in head.points and outer in head.points:
            a, b = head.points[outer].vertex, head.points[inner].vertex
            if sign < 0:
                a, b = b, a
            groups.append((np.array([a]), np.array([b]), 0.4, "its inner lip corner would pass the outer one"))
            groups.append((*_columns(head, np.array([a]), np.array([b]), axis=0), ROW_KEEP,
                           "the skin at the lip corner would fold"))
    return groups


def _rows(rig: Rig, groups: list[GapGroup], axis: int) -> GapRows | None:
    if not groups:
        return None
    v = rig.head.vertices
    above = np.concatenate([a for a, _, _, _ in groups])
    below = np.concatenate([b for _, b, _, _ in groups])
    gap0 = v[above, axis] - v[below, axis]
    keep = np.concatenate([np.minimum(VERMILION_GAP, 0.5 * np.maximum(v[a, axis] - v[b, axis], 0.0))
                           if share is None else share * (v[a, axis] - v[b, axis]) for a, b, share, _ in groups])
    why = tuple(w for a, _, _, w in groups for _ in a)
    w = rig.weights[axis::3]  # (n, k) weights along the axis
    scale = rig.units[None, :]
    return GapRows(above, below, keep, gap0, np.asarray(w[above].todense()) * scale,
                   np.asarray(w[below].todense()) * scale, why, axis)


def _columns(head: Head, top: np.ndarray, bottom: np.ndarray, axis: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Consecutive pairs (upper, lower) of the skin vertices between paired arc vertices, column
    by column (within 0.8 mm across ``axis``, on the front of the face): the rows of skin between
    two arcs must keep their order too, not only the arcs."""
    v = head.vertices
    across = 1 - axis
    above, below = [], []
    for a, b in zip(top, bottom, strict=True):
        lo_y, hi_y = sorted((v[a, axis], v[b, axis]))
        z_min = min(v[a, 2], v[b, 2]) - 0.003
        col = np.nonzero((np.abs(v[:, across] - v[a, across]) < 0.0008) & (v[:, axis] > lo_y)
                         & (v[:, axis] < hi_y) & (v[:, 2] > z_min))[0]
        col = col[np.argsort(v[col, axis])[::-1]] if v[a, axis] > v[b, axis] else col[np.argsort(v[col, axis])]
        chain = [int(a), *col.tolist(), int(b)]
        above += chain[:-1]
        below += chain[1:]
    pairs = np.unique(np.array([above, below]).T, axis=0) if above else np.zeros((0, 2), int)
    # rows thinner than half a millimetre (where two arcs meet, at the corners) are left out:
    # their order is the arcs' own, which the arc pairs keep
    pairs = pairs[np.abs(v[pairs[:, 0], axis] - v[pairs[:, 1], axis]) > 0.0005]
    # ... and so are pairs that are not neighbours on the surface (one on the lip's front, the
    # other on its inner wall)
    pairs = pairs[np.abs(v[pairs[:, 0], 2] - v[pairs[:, 1], 2]) < 0.003]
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
    go before it meets the front-most teeth behind it (0.5 mm short of them)."""
    out: dict[int, int] = {}
    if not head.teeth:
        return MappingProxyType(out)
    front = max(float(t.vertices[np.abs(t.vertices[:, 0]) < 0.004][:, 2].max()) for t in head.teeth.values())
    for fap, fp in ((17, "2.2"), (16, "2.3")):
        # either lip may cover either arch's edges (a raised lower lip covers the upper incisors)
        if fp in head.points:
            room = max(0.0, head.point(fp)[2] - front - 0.0005)
            out[fap] = int(room / head.fapu0.unit(fap))
    return MappingProxyType(out)


def _row_carry(rig: Rig, rows: GapRows, open_jaw: int) -> np.ndarray | float:
    """How much open_jaw changes each row's gap (only heights change)."""
    if rows.axis != 1 or not open_jaw:
        return 0.0
    return _carry(rig, rows.above, open_jaw) - _carry(rig, rows.below, open_jaw)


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
    if any(vals.get(f) for f in GAP_FAPS):
        all_rows = gap_rows(rig)
        carries = [_row_carry(rig, rows, vals.get(JAW_ROTATION, 0)) for rows in all_rows]
        for _ in range(2):
            for rows, carry in zip(all_rows, carries, strict=True):
                _keep_gaps(rig, rows, vals, why, carry)
    for fap, room in lip_room(head).items():
        if vals.get(fap, 0) < -room:
            vals[fap] = -room
            why.setdefault(fap, "the lip would be pushed back through the teeth")
    clamps = tuple(Clamp(f, values[f], vals[f], why[f]) for f in sorted(why) if vals[f] != values[f])
    return vals, clamps


def _keep_gaps(rig: Rig, rows: GapRows, vals: dict[int, int], why: dict[int, str], carry: np.ndarray | float) -> None:
    """Scale down the FAPs that close a gap below its least (in proportion to how much each
    closes it), over a few passes, since reducing one FAP changes the other gaps."""
    faps = [f for f in GAP_FAPS if vals.get(f) and f in rig.column_of]
    if not faps:
        return
    cols = [rig.negative_column_of.get(f, rig.column_of[f]) if vals[f] < 0 else rig.column_of[f] for f in faps]
    diff = rows.wa[:, cols] - rows.wb[:, cols]  # (p, f): the gap's change per unit of each FAP
    base = np.array([vals[f] for f in faps], float)
    factor = np.ones(len(faps))
    for _ in range(4):
        delta = diff * (base * factor)[None, :]
        short = rows.keep - (rows.gap0 + carry + delta.sum(1))
        bad = np.nonzero(short > 1e-6)[0]
        if not len(bad):
            break
        closing = np.minimum(delta[bad], 0.0)
        total = -closing.sum(1)
        keep = np.where(total > 1e-9, np.clip(1.0 - short[bad] / np.maximum(total, 1e-9), 0.0, 1.0), 1.0)
        per_fap = np.where(closing < 0, keep[:, None], 2.0)  # (bad, f)
        k = np.argmin(per_fap, axis=0)
        least = per_fap[k, np.arange(len(faps))]
        hit = least < 1.0
        if not hit.any():
            break
        factor[hit] *= least[hit]
        for j in np.nonzero(hit)[0]:
            why.setdefault(faps[j], rows.why[bad[k[j]]])
    for f, b, fac in zip(faps, base, factor, strict=True):
        if fac < 1.0:
            vals[f] = int(math.trunc(b * fac))
