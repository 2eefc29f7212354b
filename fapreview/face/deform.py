"""Applying low-level FAPs to a head: one sparse product for the skin, then rigid rotations.

MPEG-4 fixes only where each FAP's feature point goes: ``value x FAPU0/1024`` along the FAP's
positive direction (FAPU per ``fapreview.core.faps``). How the skin round it follows is the
player's choice; here it follows the raised-cosine zones of Xface (weight 1 at the feature point,
falling smoothly to 0 at a radius) inside soft region masks, so that upper-lip FAPs leave the
lower lip alone, upper-lid FAPs the lower lid, and left FAPs the right side. Where several FAPs of
one feature line push along the same axis (the three points of a brow, the points of a lip) their
zones are blended as a partition of unity, so that each feature point still moves exactly as its
own FAP says when its neighbours move too. The upper lids use MakeHuman's CC0 eye-closure unit as
their zone when the head carries it, and slide over the eyeball (tangent to it) instead of
cutting through it.

Rigid parts are rotations: the jaw about its joint (open_jaw), each eyeball about its centre
(23-26), the whole head about 7.1 (48-50), blended into the neck.

Everything per head is computed once (:func:`build_rig`, cached) so that a frame costs one sparse
matrix-vector product plus a few 3x3 rotations.
"""

from __future__ import annotations

import functools
import math
import warnings
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
import scipy.sparse as sp

from ..core.faps import ANGLE_UNIT, FAPS, LOW_LEVEL
from .errors import FaceWarning, FapValueError
from .mesh import Head

FapValues = Mapping[int, int] | Iterable[tuple[int, int]]

#: FAPs that no head of this kind can show, and why (reported, never silently dropped).
CANNOT_SHOW: Mapping[int, str] = MappingProxyType({
    1: "high-level viseme: not rendered (give low-level FAPs)",
    2: "high-level expression: not rendered (give low-level FAPs)",
    29: "pupil dilation: the iris and pupil are a texture",
    30: "pupil dilation: the iris and pupil are a texture",
    43: "tongue: the head has no tongue", 44: "tongue: the head has no tongue",
    45: "tongue: the head has no tongue", 46: "tongue: the head has no tongue",
    47: "tongue: the head has no tongue",
    65: "ears: not rigged on this head", 66: "ears: not rigged on this head",
    67: "ears: not rigged on this head", 68: "ears: not rigged on this head",
})
JAW_ROTATION = 3
EYE_ROTATIONS = {23: ("left", "yaw"), 24: ("right", "yaw"), 25: ("left", "pitch"), 26: ("right", "pitch")}
EYE_THRUST = {27: "left", 28: "right"}
HEAD_ROTATIONS = {48: "pitch", 49: "yaw", 50: "roll"}
#: Largest angle (radians) a rotation FAP may ask for before it is an error, not a warning.
ABSURD_ANGLE = math.pi
#: A linear FAP beyond this many times its practical range is an error.
ABSURD_FACTOR = 8.0
#: ... and beyond this many times, a warning.
PLAUSIBLE_FACTOR = 1.5


@dataclass(frozen=True)
class Zone:
    """How one skin FAP's influence is built: around feature point ``fp``, radius ``radius`` (in
    units of the FAPU0 named by ``scale``), inside ``mask``; FAPs with the same ``family`` share a
    partition of unity; ``direction`` is "axis" or "lid" (tangent to the eyeball)."""

    fp: str
    radius: float
    scale: str
    mask: str
    family: str | None = None
    direction: str = "axis"
    squash_x: float = 1.0
    kind: str = "raised"  # "raised" (raised cosine), "brow" (brow line + forehead), "cheek"


def _zones() -> dict[int, Zone]:
    z: dict[int, Zone] = {}
    # every vertical lip FAP - inner lip (group 2), outer lip (group 8) and the corners - is one
    # family: a partition of unity over all their feature points (masked per lip),
    # so that each point moves exactly by its own FAP whatever its neighbours do, and the lower
    # lip's FAPs do not add up with the corners' or the chin's at the same skin
    for fap, fp in ((4, "2.2"), (8, "2.6"), (9, "2.7"), (51, "8.1"), (55, "8.5"), (56, "8.6")):
        z[fap] = Zone(fp, 0.42, "MW0", "lip_upper", "mouth_y")
    for fap, fp in ((5, "2.3"), (10, "2.8"), (11, "2.9"), (52, "8.2"), (57, "8.7"), (58, "8.8")):
        z[fap] = Zone(fp, 0.42, "MW0", "lip_lower", "mouth_y")
    # the corners reach into the nasolabial region and the cheek (MakeHuman's corner-puller unit)
    for fap, fp, side in ((12, "2.4", "left"), (13, "2.5", "right"), (59, "8.3", "left"), (60, "8.4", "right")):
        z[fap] = Zone(fp, 0.9, "MW0", f"side_{side}", "mouth_y", kind="corner")
    for fap, fp, side in ((6, "2.4", "left"), (7, "2.5", "right"), (53, "8.3", "left"), (54, "8.4", "right")):
        z[fap] = Zone(fp, 0.9, "MW0", f"side_{side}", "lip_x", kind="corner")
    z[16] = Zone("2.3", 0.45, "MW0", "lip_lower")
    z[17] = Zone("2.2", 0.45, "MW0", "lip_upper")
    # the chin boss is not an anchor of the mouth's partition: when depress_chin is not set, the
    # chin's skin must follow a dropped lower lip rather than pin it (which folds it); its own
    # zone is small so that it hardly reaches the lower lip's outer contour (8.2, 11 mm above)
    z[18] = Zone("2.10", 0.3, "MW0", "jaw")
    # lids: slide over the eyeball
    z[19] = Zone("3.1", 0.32, "ES0", "lid_upper_left", direction="lid", squash_x=0.6)
    z[20] = Zone("3.2", 0.32, "ES0", "lid_upper_right", direction="lid", squash_x=0.6)
    z[21] = Zone("3.3", 0.30, "ES0", "lid_lower_left", direction="lid", squash_x=0.6)
    z[22] = Zone("3.4", 0.30, "ES0", "lid_lower_right", direction="lid", squash_x=0.6)
    # brows: a lateral partition of unity along each brow times a vertical profile that is 1 on
    # the brow line, 0 at the upper lid and fades slowly up the forehead (the frontalis lifts the
    # whole forehead's skin; a short fall-off above the brow folds it for large raises)
    for fap, fp, side in ((31, "4.1", "left"), (33, "4.3", "left"), (35, "4.5", "left"),
                          (32, "4.2", "right"), (34, "4.4", "right"), (36, "4.6", "right")):
        z[fap] = Zone(fp, BROW_REACH, "ES0", f"brow_{side}", f"brow_{side}_y", kind="brow")
    z[37] = Zone("4.1", 0.4, "ES0", "brow_left")
    z[38] = Zone("4.2", 0.4, "ES0", "brow_right")
    # cheeks: 39/40 puff; 41/42 lift the cheek mass, the lower lid following only partly
    z[39] = Zone("5.1", 0.5, "ES0", "cheek_left")
    z[40] = Zone("5.2", 0.5, "ES0", "cheek_right")
    z[41] = Zone("5.3", CHEEK_REACH, "ES0", "side_left", kind="cheek")
    z[42] = Zone("5.4", CHEEK_REACH, "ES0", "side_right", kind="cheek")
    # nose
    z[61] = Zone("9.1", 0.25, "ENS0", "side_left")
    z[62] = Zone("9.2", 0.25, "ENS0", "side_right")
    z[63] = Zone("9.3", 0.35, "ENS0", "all")
    z[64] = Zone("9.3", 0.35, "ENS0", "all")
    return z


#: Reach of a brow raise's zone (x ES0): up the forehead, ~80 mm on the default head.
BROW_REACH = 1.45
#: How far above the brow line the forehead still follows a raise, in ES0 (~65 mm).
FOREHEAD_HEIGHT = 1.1
#: Reach of a cheek lift's zone (x ES0).
CHEEK_REACH = 0.75
#: Share of a cheek lift that the lower lid's margin takes (the rest is taken up by the skin
#: between the cheek bone and the lid bunching up; it must stay well above 1 - distance/lift
#: for the skin not to fold: on the default head 5.3 is 20 mm below the lid, a 400-ENS lift 18 mm).
LID_FOLLOWS_CHEEK = 0.22

ZONES: Mapping[int, Zone] = MappingProxyType(_zones())
#: jaw translations share the jaw map as their zone
JAW_TRANSLATIONS = (14, 15)


def _smoothstep(x: np.ndarray, a: float, b: float) -> np.ndarray:
    t = np.clip((x - a) / (b - a), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def raised_cosine(t: np.ndarray) -> np.ndarray:
    """Xface's fall-off, halved so the feature point gets exactly 1: 0.5 (1 + cos(pi t)), 0 past 1."""
    return np.where(t < 1.0, 0.5 * (1.0 + np.cos(np.pi * np.minimum(t, 1.0))), 0.0)


@dataclass(frozen=True, eq=False)
class Rig:
    """Everything precomputed for one head; ``weights`` is (3n, k) sparse, column j = FAP ``columns[j]``."""

    head: Head
    weights: sp.csr_matrix
    columns: tuple[int, ...]
    column_of: Mapping[int, int]
    negative_column_of: Mapping[int, int]  # FAP -> column used for its negative values
    units: np.ndarray  # (k,) model units per FAP value of each column
    jaw: np.ndarray | None  # (n,) jaw weight
    head_weight: np.ndarray  # (n,) how much of the head rotation each skin vertex takes
    supported: frozenset[int]
    unsupported: Mapping[int, str]
    normal_matrix: sp.csr_matrix  # (n, m) vertex <- face incidence, for normals
    edge_matrices: tuple[sp.csr_matrix, sp.csr_matrix]  # (m, n): edges v1 - v0 and v2 - v0 per face
    eye_guard: Mapping[str, tuple[np.ndarray, np.ndarray, float]]  # side -> (vertices, floor r, R)
    order_guards: tuple[OrderGuard, ...] = ()


@dataclass(frozen=True, eq=False)
class OrderGuard:
    """Keeps one arc above another (upper lip over lower lip, upper lid over lower lid).

    ``upper``/``lower`` are paired vertices (same x in the neutral face); where a pose puts a
    lower one higher than its partner minus ``gap``, the overlap is undone by moving the two
    apart, each in proportion to how far the *other* one was driven: the arc a FAP pushes keeps
    its place (its feature point stays exact) and the passive arc yields, as a lip pressed
    against the other pushes it. The correction spreads smoothly to the skin round each arc
    (``spread_*``, (n, pairs) sparse, 1 at the pair's own vertex)."""

    name: str
    upper: np.ndarray
    lower: np.ndarray
    gap: np.ndarray
    spread_upper: sp.csr_matrix  # (n, distinct upper vertices)
    spread_lower: sp.csr_matrix
    upper_anchor: np.ndarray  # pair -> column of spread_upper
    lower_anchor: np.ndarray

    def apply(self, skin: np.ndarray, neutral: np.ndarray) -> np.ndarray:
        over = skin[self.lower, 1] - skin[self.upper, 1] + self.gap
        if not (over > 0).any():
            return skin
        du = np.abs(skin[self.upper, 1] - neutral[self.upper, 1])
        dl = np.abs(skin[self.lower, 1] - neutral[self.lower, 1])
        share_upper = (dl + 1e-7) / (du + dl + 2e-7)
        for _ in range(3):
            over = np.maximum(skin[self.lower, 1] - skin[self.upper, 1] + self.gap, 0.0)
            if not (over > 1e-7).any():
                break
            # per arc vertex the largest push any of its pairs asks for
            cu = np.zeros(self.spread_upper.shape[1])
            cl = np.zeros(self.spread_lower.shape[1])
            np.maximum.at(cu, self.upper_anchor, over * share_upper)
            np.maximum.at(cl, self.lower_anchor, over * (1.0 - share_upper))
            skin[:, 1] += self.spread_upper @ cu
            skin[:, 1] -= self.spread_lower @ cl
        return skin


def masks(head: Head) -> dict[str, np.ndarray]:
    """Soft region masks in [0, 1] per skin vertex; why each exists is in the module docstring."""
    v = head.vertices
    x, y = v[:, 0], v[:, 1]
    pts = head.points
    m: dict[str, np.ndarray] = {"all": np.ones(len(v))}
    # the left/right split itself is the per-zone ramp (_side_ramp); these only name the side
    m["side_left"] = np.ones(len(v))
    m["side_right"] = np.ones(len(v))
    jaw = jaw_map(head)
    m["jaw"] = _smoothstep(jaw, 0.25, 0.6)
    m["lip_lower"] = _smoothstep(jaw, 0.3, 0.6)
    m["lip_upper"] = 1.0 - m["lip_lower"]
    for side, (inner, outer, top) in (("left", ("3.11", "3.7", "3.1")), ("right", ("3.8", "3.12", "3.2"))):
        if not all(fp in pts for fp in (inner, outer)):
            a = b = None
        else:
            a, b = head.point(inner), head.point(outer)
        if a is None:
            chord = np.full(len(v), head.point(top)[1] - 0.4 * head.fapu0.IRISD0)
        else:
            t = np.clip((x - a[0]) / (b[0] - a[0]), 0.0, 1.0)
            chord = a[1] + t * (b[1] - a[1])
        above = _smoothstep(y - chord, -0.0008, 0.0008)
        s = m[f"side_{side}"]
        m[f"lid_upper_{side}"] = above * s
        m[f"lid_lower_{side}"] = (1.0 - above) * s
        arc = _arc(head, f"lid_margin_{side}", -1.0)
        if arc is not None:
            # the lower lid's FAPs fade out within a lid gap above its margin instead of at the
            # corners' chord: at the canthi the upper lid rises a little with the lower one
            # rather than the skin tearing between them (the lid guard keeps them apart)
            y_low = _arc_height(head, arc, x)
            gap = head.fapu0.IRISD0
            m[f"lid_lower_{side}"] = (1.0 - _smoothstep(y - y_low, 0.0, 0.9 * gap)) * s
        brow_base = head.point(top)[1]
        m[f"brow_{side}"] = _smoothstep(y - brow_base, 0.002, 0.009) * s
        low = {"left": "3.3", "right": "3.4"}[side]
        lid_y = head.point(low)[1] if low in pts else brow_base - head.fapu0.IRISD0
        m[f"cheek_{side}"] = _smoothstep(lid_y - y, 0.001, 0.007) * s
    return m


def _side_ramp(head: Head, zone: Zone) -> np.ndarray:
    """A left/right mask that crosses the midline smoothly, from 1 at ``ramp`` on the feature
    point's side to 0 at ``ramp`` on the other (ramp = 0.4 x the point's distance from the
    midline, at least 3 mm): the same FAP on both sides then moves the midline as much as either
    side, with no fold, and one side's FAP leaves the other side (past the ramp) alone.
    1 everywhere for midline feature points."""
    px = head.point(zone.fp)[0]
    if abs(px) < 1e-4:
        return np.ones(head.n_vertices)
    ramp = side_ramp_width(px)
    return _smoothstep(np.sign(px) * head.vertices[:, 0], -ramp, ramp)


def side_ramp_width(px: float) -> float:
    """Half-width (metres) of the midline crossing of a side FAP whose point is at x = ``px``."""
    return max(0.003, 0.4 * abs(px))


def jaw_map(head: Head) -> np.ndarray:
    """The jaw's weight per vertex: the head's own map if it has one, else a geometric guess
    (below the lip corners, fading over a third of the mouth-nose distance)."""
    if "jaw" in head.maps:
        return np.asarray(head.maps["jaw"])
    y_mouth = (head.point("2.2")[1] + head.point("2.3")[1]) / 2 if "2.3" in head.points else head.point("2.2")[1]
    return 1.0 - _smoothstep(head.vertices[:, 1], y_mouth - 0.3 * head.fapu0.MNS0, y_mouth)


def _lid_directions(head: Head, side: str, sign: float) -> np.ndarray:
    """Per-vertex motion for a lid FAP: "down" (sign -1) or "up" projected onto the eyeball's
    tangent plane, scaled so that its vertical component is exactly 1 (the FAP's own measure)."""
    n = head.n_vertices
    d = np.tile([0.0, sign, 0.0], (n, 1))
    key = f"eye_{side}"
    if key not in head.pivots:
        return d
    r = head.vertices - head.pivots[key]
    r /= np.maximum(np.linalg.norm(r, axis=1, keepdims=True), 1e-12)
    t = d - (d * r).sum(1, keepdims=True) * r
    ty = np.abs(t[:, 1])
    ok = ty > 0.5
    t[ok] /= ty[ok, None]
    t[~ok] = d[~ok]
    return t


def _zone_weights(head: Head, zone: Zone, mk: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(raised-cosine envelope times mask, distance to the feature point) for one zone.

    A "corner" zone (lip corners) reaches further: where MakeHuman's corner-puller unit moves
    the skin (nasolabial region, cheek) its normalised magnitude is the envelope, cut smoothly
    to 0 at the zone's radius."""
    v = head.vertices
    p = head.point(zone.fp)
    delta = v - p
    delta[:, 0] *= zone.squash_x
    dist = np.linalg.norm(delta, axis=1)
    radius = zone.radius * getattr(head.fapu0, zone.scale)
    if zone.kind == "corner":
        env = raised_cosine(dist / (0.5 * head.fapu0.MW0))
        if "corner_puller" in head.maps:
            env = np.maximum(env, np.asarray(head.maps["corner_puller"]))
        env = env * (1.0 - _smoothstep(dist, 0.7 * radius, radius))
    else:
        env = raised_cosine(dist / radius)
    return env * mk[zone.mask] * _side_ramp(head, zone), dist


def _arc(head: Head, key: str, sign: float) -> np.ndarray | None:
    """Vertices of a contact arc (``map_<key>`` == sign), sorted by x; None if the head lacks it."""
    if key not in head.maps:
        return None
    idx = np.nonzero(np.asarray(head.maps[key]) * sign > 0.5)[0]
    if len(idx) < 2:
        return None
    return idx[np.argsort(head.vertices[idx, 0])]


def _arc_height(head: Head, arc: np.ndarray, x: np.ndarray) -> np.ndarray:
    """y of an arc at each x (piecewise linear; its end heights beyond its ends)."""
    return np.interp(x, head.vertices[arc, 0], head.vertices[arc, 1])


def _brow_weights(head: Head, side: str) -> dict[str, np.ndarray] | None:
    """Weights of one brow's three raise FAPs (by feature point), or None without 4.x points.

    Lateral: smoothstep hats between the inner, middle and outer points (a partition of unity
    along the brow: each point moves by exactly its own FAP, the brow between them follows
    smoothly). Vertical: 1 on the brow line (through the three points), 0 just above the upper
    lid's margin, and up the forehead a slow fall-off over FOREHEAD_HEIGHT x ES0, so that even a
    raise of 25 mm (560 ENS units) stretches the forehead instead of folding it."""
    names = ("4.1", "4.3", "4.5") if side == "left" else ("4.2", "4.4", "4.6")
    if not all(n in head.points for n in names):
        return None
    v = head.vertices
    sgn = 1.0 if side == "left" else -1.0
    ax = sgn * v[:, 0]
    pts = np.array([head.point(n) for n in names])
    xi, xm, xo = sgn * pts[:, 0]
    hats = {names[0]: 1.0 - _smoothstep(ax, xi, xm), names[2]: _smoothstep(ax, xm, xo)}
    hats[names[1]] = 1.0 - hats[names[0]] - hats[names[2]]
    y_brow = np.interp(ax, [xi, xm, xo], pts[:, 1])
    u = v[:, 1] - y_brow
    es = head.fapu0.ES0
    up = 1.0 - _smoothstep(u, 0.004, FOREHEAD_HEIGHT * es)
    arc = _arc(head, f"lid_margin_{side}", +1.0)
    if arc is not None:
        y_lid = np.interp(ax, sgn * v[arc, 0][::int(sgn)], v[arc, 1][::int(sgn)])
    else:
        top = "3.1" if side == "left" else "3.2"
        y_lid = np.full(len(v), head.point(top)[1]) if top in head.points else y_brow - 0.012
    down = _smoothstep(v[:, 1], y_lid + 0.0015, np.maximum(y_brow - 0.002, y_lid + 0.003))
    vertical = np.where(u >= 0, up, down)
    front = _smoothstep(v[:, 2], pts[0, 2] - 0.11, pts[0, 2] - 0.05)  # not the back of the head
    lateral = 1.0 - _smoothstep(ax, xo + 0.15 * es, xo + 0.45 * es)
    ramp = _smoothstep(ax, -side_ramp_width(pts[0, 0]), side_ramp_width(pts[0, 0]))
    common = vertical * front * lateral * ramp
    reach = BROW_REACH * es
    out = {}
    for n, h in hats.items():
        d = np.linalg.norm(v - head.point(n), axis=1)
        out[n] = np.clip(h, 0.0, 1.0) * common * (1.0 - _smoothstep(d, 0.85 * reach, reach))
    return out


def _cheek_weights(head: Head, zone: Zone) -> np.ndarray:
    """Weight of a cheek lift (41/42): the cheek mass round 5.3/5.4 rises; the skin between it
    and the lower lid takes up the difference evenly (a linear profile, so it bunches but never
    folds while the lift stays below distance / (1 - LID_FOLLOWS_CHEEK)); the lower lid's margin
    rises by LID_FOLLOWS_CHEEK of the lift, the upper lid not at all. Below 5.3 the weight falls
    off over 0.55 ES0, sideways over 0.45 ES0."""
    v = head.vertices
    p = head.point(zone.fp)
    side = "left" if p[0] > 0 else "right"
    es = head.fapu0.ES0
    arc = _arc(head, f"lid_margin_{side}", -1.0)
    if arc is not None:
        y_lid = _arc_height(head, arc, v[:, 0])
    else:
        low = "3.3" if side == "left" else "3.4"
        y_lid = np.full(len(v), head.point(low)[1] if low in head.points else p[1] + 0.012)
    y_lid = np.maximum(y_lid, p[1] + 0.004)
    t = (v[:, 1] - p[1]) / (y_lid - p[1])
    f = LID_FOLLOWS_CHEEK
    below = raised_cosine((p[1] - v[:, 1]) / (0.55 * es))
    between = 1.0 - (1.0 - f) * np.clip(t, 0.0, 1.0)
    # above the lower lid's margin the share f fades out within 8 mm: the upper lid's margin (a
    # lid gap, 8.5 mm, above) stays, the canthi and the skin beside the eye rise a little with
    # the lower lid instead of tearing from it
    above = f * (1.0 - _smoothstep(v[:, 1] - y_lid, 0.0, 0.008))
    vertical = np.where(t <= 0, below, np.where(t <= 1.0, between, above))
    lateral = raised_cosine(np.abs(v[:, 0] - p[0]) / (0.45 * es))
    front = _smoothstep(v[:, 2], p[2] - 0.04, p[2] - 0.02)
    reach = 1.0 - _smoothstep(np.linalg.norm(v - p, axis=1), 0.85 * zone.radius * es, zone.radius * es)
    return vertical * lateral * front * reach * _side_ramp(head, zone)


def _lid_raise_weights(head: Head, side: str, closure: np.ndarray, mask: np.ndarray) -> np.ndarray | None:
    """Zone of a negative close_t_*_eyelid (raising the upper lid): the closure map is too narrow
    for it (the skin over the lid would fold into itself); here the weight falls linearly from 1
    at the margin to 0 just under the brow, across the lid's width as the closure map has it at
    the margin."""
    arc = _arc(head, f"lid_margin_{side}", +1.0)
    brow = ("4.1", "4.3", "4.5") if side == "left" else ("4.2", "4.4", "4.6")
    if arc is None or not all(b in head.points for b in brow):
        return None
    v = head.vertices
    x = v[:, 0]
    y_margin = _arc_height(head, arc, x)
    bp = np.array([head.point(b) for b in brow])
    order = np.argsort(bp[:, 0])
    y_brow = np.interp(x, bp[order, 0], bp[order, 1]) - 0.002
    t = (v[:, 1] - y_margin) / np.maximum(y_brow - y_margin, 0.004)
    lateral = np.interp(x, v[arc, 0], closure[arc])
    return np.clip(1.0 - t, 0.0, 1.0) * np.clip(lateral, 0.0, 1.0) * mask


def masks_lid_upper(head: Head, side: str) -> np.ndarray:
    """1 on the upper lid (above the chord between the eye's corners, within the eye's width),
    0 elsewhere, soft at the edges."""
    inner, outer = ("3.11", "3.7") if side == "left" else ("3.8", "3.12")
    top = "3.1" if side == "left" else "3.2"
    v = head.vertices
    if not all(fp in head.points for fp in (inner, outer)):
        return _smoothstep(v[:, 1] - head.point(top)[1], -0.005, -0.003)
    a, b = head.point(inner), head.point(outer)
    t = np.clip((v[:, 0] - a[0]) / (b[0] - a[0]), 0.0, 1.0)
    chord = a[1] + t * (b[1] - a[1])
    lo, hi = sorted((a[0], b[0]))
    within = _smoothstep(v[:, 0], lo - 0.004, lo) * (1.0 - _smoothstep(v[:, 0], hi, hi + 0.004))
    return _smoothstep(v[:, 1] - chord, -0.0008, 0.0008) * within


def _eye_slide_directions(head: Head, side: str, sign: float) -> np.ndarray:
    """Vertical motion that turns into sliding over the eyeball (tangent) near it: tangent within
    3 mm of the ball, the plain axis from 10 mm on."""
    d = np.tile([0.0, sign, 0.0], (head.n_vertices, 1))
    key = f"eye_{side}"
    if key not in head.pivots or side not in head.eyes:
        return d
    eye = head.eyes[side]
    radius = float(np.percentile(np.linalg.norm(eye.vertices - eye.centre, axis=1), 95))
    r = np.linalg.norm(head.vertices - head.pivots[key], axis=1)
    b = 1.0 - _smoothstep(r, radius + 0.003, radius + 0.010)
    return d + b[:, None] * (_lid_directions(head, side, sign) - d)


def _order_guard(head: Head, name: str, key: str, region_upper: np.ndarray, region_lower: np.ndarray,
                 gap: float, radius: float) -> OrderGuard | None:
    """Pairs of an arc's upper and lower vertices (nearest x, both ways) and their spreads."""
    up, lo = _arc(head, key, +1.0), _arc(head, key, -1.0)
    if up is None or lo is None:
        return None
    v = head.vertices
    pairs = {(int(up[np.argmin(np.abs(v[up, 0] - v[k, 0]))]), int(k)) for k in lo}
    pairs |= {(int(k), int(lo[np.argmin(np.abs(v[lo, 0] - v[k, 0]))])) for k in up}
    pairs_a = np.array(sorted(pairs))
    u_idx, l_idx = pairs_a[:, 0], pairs_a[:, 1]
    neutral_gap = v[u_idx, 1] - v[l_idx, 1]
    g = np.minimum(gap, np.maximum(neutral_gap, 0.0) * 0.5)
    g = np.where(neutral_gap < 0, neutral_gap, g)  # never acts on the neutral face

    def spread(anchors: np.ndarray, region: np.ndarray) -> sp.csr_matrix:
        d = np.linalg.norm(v[:, None, :] - v[anchors][None, :, :], axis=2)  # (n, k)
        near = (d.min(1) < radius) & (region > 0.5)
        near[anchors] = True
        rows = np.nonzero(near)[0]
        dd = d[rows]
        exact = dd < 1e-9
        inv = 1.0 / np.maximum(dd, 1e-9) ** 2
        has = exact.any(1)
        inv[has] = exact[has] / exact[has].sum(1, keepdims=True)
        phi = inv / inv.sum(1, keepdims=True)
        env = raised_cosine(dd.min(1) / radius)
        w = phi * env[:, None]
        r, c = np.nonzero(w > 1e-6)
        return sp.csr_matrix((w[r, c], (rows[r], c)), shape=(len(v), len(anchors)))

    u_unique, u_inv = np.unique(u_idx, return_inverse=True)
    l_unique, l_inv = np.unique(l_idx, return_inverse=True)
    return OrderGuard(name, u_idx, l_idx, g, spread(u_unique, region_upper), spread(l_unique, region_lower),
                      u_inv, l_inv)


@functools.lru_cache(maxsize=4)
def build_rig(head: Head) -> Rig:
    """Precompute the sparse influence matrix and rigid-part weights of a head (cached per head)."""
    mk = masks(head)
    n = head.n_vertices
    cols: list[int] = []
    unsupported: dict[int, str] = dict(CANNOT_SHOW)
    per_fap: dict[int, np.ndarray] = {}
    fap_dirs: dict[int, np.ndarray] = {}
    raw: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    negative: dict[int, np.ndarray] = {}  # FAPs whose negative values use another zone
    brows = {side: _brow_weights(head, side) for side in ("left", "right")}
    for fap, zone in ZONES.items():
        if zone.fp not in head.points:
            unsupported[fap] = f"feature point {zone.fp} is not on this head"
            continue
        if zone.kind == "brow" and brows[zone.mask[5:]] is not None:
            per_fap[fap] = brows[zone.mask[5:]][zone.fp]
        elif zone.kind == "cheek":
            per_fap[fap] = _cheek_weights(head, zone)
        else:
            raw[fap] = _zone_weights(head, zone, mk)
    families: dict[str, list[int]] = {}
    for fap, zone in ZONES.items():
        if fap in raw:
            if zone.family:
                families.setdefault(zone.family, []).append(fap)
            else:
                per_fap[fap] = raw[fap][0]
    for members in families.values():
        env = np.stack([raw[f][0] for f in members])  # (k, n)
        dist = np.stack([raw[f][1] for f in members])
        at_fp = dist < 1e-9
        inv = env / np.maximum(dist, 1e-9) ** 2
        inv[:, at_fp.any(0)] = at_fp[:, at_fp.any(0)].astype(float)
        total = inv.sum(0)
        phi = np.divide(inv, total, out=np.zeros_like(inv), where=total > 0)
        envelope = np.minimum(env.sum(0), 1.0)
        for i, f in enumerate(members):
            per_fap[f] = per_fap.get(f, 0) + phi[i] * envelope
    # the upper lids: MakeHuman's closure unit where the head has it
    for fap, side in ((19, "left"), (20, "right")):
        key = f"lid_upper_{side}"
        if fap in per_fap and key in head.maps:
            per_fap[fap] = np.asarray(head.maps[key]) * mk[key]
            raise_map = _lid_raise_weights(head, side, np.asarray(head.maps[key]), mk[key])
            if raise_map is not None:
                negative[fap] = raise_map
    for fap in per_fap:
        zone = ZONES[fap]
        axis = np.asarray(FAPS[fap].axis, float)
        if zone.direction == "lid":
            side = "left" if fap % 2 == 1 else "right"
            fap_dirs[fap] = _lid_directions(head, side, axis[1])
        elif zone.kind == "cheek":
            fap_dirs[fap] = _eye_slide_directions(head, "left" if fap % 2 == 1 else "right", axis[1])
        else:
            fap_dirs[fap] = np.tile(axis, (n, 1))
    jaw = None
    if "jaw" in head.pivots and "2.1" in head.points:
        jaw = jaw_map(head)
        for fap in JAW_TRANSLATIONS:
            per_fap[fap] = jaw
            fap_dirs[fap] = np.tile(np.asarray(FAPS[fap].axis, float), (n, 1))
    else:
        for fap in (JAW_ROTATION, *JAW_TRANSLATIONS):
            unsupported[fap] = "the head has no jaw joint or no feature point 2.1"
    rows, colidx, data = [], [], []
    neg_cols: dict[int, int] = {}
    for fap, w in [(f, per_fap[f]) for f in sorted(per_fap)] + [(-f, negative[f]) for f in sorted(negative)]:
        if fap < 0:
            neg_cols[-fap] = len(cols)
            fap = -fap
        nz = np.nonzero(w > 1e-6)[0]
        j = len(cols)
        cols.append(fap)
        for k in range(3):
            vals = w[nz] * fap_dirs[fap][nz, k]
            keep = vals != 0
            rows.append(3 * nz[keep] + k)
            colidx.append(np.full(int(keep.sum()), j))
            data.append(vals[keep])
    weights = sp.csr_matrix((np.concatenate(data), (np.concatenate(rows), np.concatenate(colidx))),
                            shape=(3 * n, len(cols)))
    for fap, (side, _) in EYE_ROTATIONS.items():
        if side not in head.eyes:
            unsupported[fap] = f"the head has no {side} eyeball"
    for fap, side in EYE_THRUST.items():
        if side not in head.eyes:
            unsupported[fap] = f"the head has no {side} eyeball"
    if "7.1" not in head.pivots:
        for fap in HEAD_ROTATIONS:
            unsupported[fap] = "the head has no feature point 7.1"
    y_cut = float(head.vertices[:, 1].min())
    y_chin = float(head.point("2.1")[1]) if "2.1" in head.points else y_cut + 0.04
    head_weight = _smoothstep(head.vertices[:, 1], y_cut + 0.003, y_chin - 0.01)
    supported = frozenset(f for f in LOW_LEVEL if f not in unsupported)
    f = head.faces
    m = len(f)
    normal_matrix = sp.csr_matrix((np.ones(3 * m), (f.T.ravel(), np.tile(np.arange(m), 3))), shape=(n, m))
    rows = np.r_[np.arange(m), np.arange(m)]
    edges = tuple(sp.csr_matrix((np.r_[np.ones(m), -np.ones(m)], (rows, np.r_[f[:, k], f[:, 0]])), shape=(m, n))
                  for k in (1, 2))
    units = np.array([head.fapu0.unit(c) for c in cols])
    guard = {}
    for side, eye in head.eyes.items():
        radius = float(np.percentile(np.linalg.norm(eye.vertices - eye.centre, axis=1), 95))
        r0 = np.linalg.norm(head.vertices - eye.centre, axis=1)
        near = np.nonzero((r0 >= radius) & (r0 < radius + 0.012))[0]
        guard[side] = (near, np.minimum(r0[near], radius + 0.0006), radius)
    order = [_order_guard(head, "lips", "lip_contact", mk["lip_upper"], mk["lip_lower"], 0.0, 0.006)]
    for side in ("left", "right"):
        upper = masks_lid_upper(head, side)
        order.append(_order_guard(head, f"lids_{side}", f"lid_margin_{side}", upper, 1.0 - upper,
                                  0.0003, 0.004))
    return Rig(head=head, weights=weights, columns=tuple(cols),
               column_of=MappingProxyType({c: i for i, c in enumerate(cols) if i not in neg_cols.values()}),
               negative_column_of=MappingProxyType(neg_cols), units=units,
               jaw=jaw, head_weight=head_weight, supported=supported,
               unsupported=MappingProxyType(unsupported), normal_matrix=normal_matrix, edge_matrices=edges,
               eye_guard=MappingProxyType(guard), order_guards=tuple(g for g in order if g is not None))


# ------------------------------------------------------------------------------------ values
def as_dict(values: FapValues) -> dict[int, int]:
    """FAP values as ``{fap: int}`` from a mapping or (fap, value) pairs."""
    items = values.items() if isinstance(values, Mapping) else values
    out: dict[int, int] = {}
    for fap, value in items:
        fap = int(fap)
        if fap not in FAPS:
            raise FapValueError(f"FAP {fap} does not exist: FAPs are numbered 1-68")
        out[fap] = int(value)
    return out


def unsupported_faps(values: FapValues, head: Head | None = None) -> dict[int, str]:
    """The FAPs in ``values`` (non-zero) that this head cannot show, each with the reason."""
    vals = as_dict(values)
    table = build_rig(head).unsupported if head is not None else CANNOT_SHOW
    return {f: table[f] for f in sorted(vals) if vals[f] != 0 and f in table}


def check_values(values: FapValues) -> list[str]:
    """Warnings for implausible values; raises :class:`FapValueError` for absurd ones.

    MPEG-4 sets no normative limits; "plausible" is Greta's editor range (the FAP table's
    practical range) times 1.5, and for rotations up to 90 degrees; "absurd" is 8 times that
    range, or a rotation past 180 degrees, which no face can make.
    """
    out = []
    for fap, value in as_dict(values).items():
        info = FAPS[fap]
        if info.high_level or value == 0:
            continue
        if info.unidirectional and value < 0 and fap in (3, 14):
            out.append(f"FAP {fap} ({info.name}) is unidirectional; {value} < 0 moves it the other way")
        if info.is_rotation:
            angle = abs(value) * ANGLE_UNIT
            if angle > ABSURD_ANGLE:
                raise FapValueError(f"FAP {fap} ({info.name}) = {value} is a rotation of "
                                    f"{math.degrees(angle):.0f} degrees: not a face")
            limit = max(abs(x) for x in info.practical_range) if info.practical_range else 0
            if angle > max(limit * ANGLE_UNIT, math.pi / 2):
                out.append(f"FAP {fap} ({info.name}) = {value}: {math.degrees(angle):.0f} degrees is "
                           "beyond any plausible range")
            continue
        if not info.practical_range:
            continue
        limit = max(abs(x) for x in info.practical_range)
        if abs(value) > ABSURD_FACTOR * limit:
            raise FapValueError(f"FAP {fap} ({info.name}) = {value} is more than {ABSURD_FACTOR:g} times "
                                f"its practical range ({info.practical_range[0]}..{info.practical_range[1]})")
        if abs(value) > PLAUSIBLE_FACTOR * limit:
            out.append(f"FAP {fap} ({info.name}) = {value} is far outside its practical range "
                       f"({info.practical_range[0]}..{info.practical_range[1]}); the face will look broken")
    return out


# ---------------------------------------------------------------------------------- rotations
def rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def jaw_angle(head: Head, drop: float) -> float:
    """The jaw rotation (radians about +x through the joint) that lowers 2.1 by ``drop`` metres.

    Opening rotates the chin down and back on a circle about the joint; MPEG-4 measures
    open_jaw as the chin's vertical displacement, so the angle is solved from it exactly.
    """
    if drop == 0:
        return 0.0
    r = head.point("2.1") - head.pivots["jaw"]
    ry, rz = r[1], r[2]
    radius = math.hypot(ry, rz)
    phi = math.atan2(rz, ry)
    target = (ry - drop) / radius
    if target < -1.0:
        target = -1.0  # the chin cannot drop further than the circle's bottom
    if target > 1.0:
        target = 1.0
    return math.acos(target) - phi


@dataclass(frozen=True, eq=False)
class Pose:
    """A deformed head: skin vertices and normals, eyeball vertices, and how far the skin moved
    before the head rotation (for heat maps)."""

    skin: np.ndarray  # (n, 3)
    normals: np.ndarray  # (n, 3)
    eyes: Mapping[str, np.ndarray]
    local_displacement: np.ndarray  # (n,) metres
    #: rigid 4x4 transforms of the head's teeth ("upper": the head's rotation; "lower": jaw
    #: translation, jaw rotation, then the head's rotation); empty for a head without teeth
    teeth: Mapping[str, np.ndarray] = field(default_factory=lambda: MappingProxyType({}))
    #: how far the inner lip contour is open beyond the neutral face (metres, the largest gap
    #: in height between paired upper and lower contact-arc vertices, before the head rotation); 0 if
    #: the head has no contact arcs
    mouth_open: float = 0.0


def deform(rig: Rig, values: FapValues, *, warn: bool = True) -> Pose:
    """Apply FAP values to the head: skin FAPs (one sparse product), then jaw, eyes, head.

    FAPs the head cannot show are skipped with a :class:`FaceWarning` naming them (``warn``);
    absurd values raise :class:`FapValueError`.
    """
    head = rig.head
    vals = as_dict(values)
    problems = check_values(vals)
    if warn:
        for msg in problems:
            warnings.warn(msg, FaceWarning, stacklevel=2)
        missing = {f: r for f, r in rig.unsupported.items() if vals.get(f)}
        if missing:
            warnings.warn("not shown by this head: " + "; ".join(f"FAP {f} ({FAPS[f].name}): {r}"
                                                                   for f, r in sorted(missing.items())),
                          FaceWarning, stacklevel=2)
    s = np.zeros(len(rig.columns))
    for fap, value in vals.items():
        j = rig.column_of.get(fap)
        if j is not None:
            if value < 0 and fap in rig.negative_column_of:
                j = rig.negative_column_of[fap]
            s[j] = value
    skin = head.vertices + (rig.weights @ (s * rig.units)).reshape(-1, 3)
    open_jaw = vals.get(JAW_ROTATION, 0)
    jaw_tf = np.eye(4)
    if rig.jaw is not None:
        for fap in JAW_TRANSLATIONS:
            if vals.get(fap):
                jaw_tf[:3, 3] += vals[fap] * head.fapu0.unit(fap) * np.asarray(FAPS[fap].axis, float)
    if open_jaw and rig.jaw is not None:
        theta = jaw_angle(head, open_jaw * head.fapu0.unit(JAW_ROTATION))
        joint = head.pivots["jaw"]
        moved = (skin - joint) @ rot_x(theta).T + joint
        skin = skin + rig.jaw[:, None] * (moved - skin)
        jaw_tf = _about(rot_x(theta), joint) @ jaw_tf
    # the upper lip stays over the lower one, each upper lid over its lower lid
    for og in rig.order_guards:
        og.apply(skin, head.vertices)
    # skin that was outside an eyeball stays outside it (a raised cheek or a closing lid slides
    # over the ball instead of cutting through it)
    for side, (near, floor, _) in rig.eye_guard.items():
        c = head.eyes[side].centre
        d = skin[near] - c
        r = np.linalg.norm(d, axis=1)
        inside = r < floor
        if inside.any():
            idx = near[inside]
            skin[idx] = c + d[inside] * (floor[inside] / np.maximum(r[inside], 1e-12))[:, None]
    local = np.linalg.norm(skin - head.vertices, axis=1)
    mouth_open = 0.0
    for og in rig.order_guards:
        if og.name == "lips":
            d = skin[og.upper] - skin[og.lower]
            d0 = head.vertices[og.upper] - head.vertices[og.lower]
            mouth_open = max(0.0, float(np.max(d[:, 1] - d0[:, 1])))
    eyes: dict[str, np.ndarray] = {}
    for side, eye in head.eyes.items():
        yaw = vals.get(23 if side == "left" else 24, 0) * ANGLE_UNIT
        pitch = vals.get(25 if side == "left" else 26, 0) * ANGLE_UNIT
        thrust = vals.get(27 if side == "left" else 28, 0) * head.fapu0.unit(27)
        r = rot_y(yaw) @ rot_x(pitch)
        eyes[side] = (eye.vertices - eye.centre) @ r.T + eye.centre + np.array([0.0, 0.0, thrust])
    angles = {name: vals.get(f, 0) * ANGLE_UNIT for f, name in HEAD_ROTATIONS.items()}
    head_tf = np.eye(4)
    if any(angles.values()) and "7.1" in head.pivots:
        r = rot_y(angles["yaw"]) @ rot_x(angles["pitch"]) @ rot_z(angles["roll"])
        c = head.pivots["7.1"]
        moved = (skin - c) @ r.T + c
        skin = skin + rig.head_weight[:, None] * (moved - skin)
        eyes = {k: (e - c) @ r.T + c for k, e in eyes.items()}
        head_tf = _about(r, c)
    teeth = {}
    if "upper" in head.teeth:
        teeth["upper"] = head_tf
    if "lower" in head.teeth:
        teeth["lower"] = head_tf @ jaw_tf
    return Pose(skin=skin, normals=vertex_normals(rig, skin), eyes=MappingProxyType(eyes),
                local_displacement=local, teeth=MappingProxyType(teeth), mouth_open=mouth_open)


def _about(r: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """The 4x4 transform rotating by ``r`` about ``centre``."""
    tf = np.eye(4)
    tf[:3, :3] = r
    tf[:3, 3] = centre - r @ centre
    return tf


def teeth_vertices(rig: Rig, pose: Pose, name: str) -> np.ndarray:
    """Where an arch's vertices are in a pose ("upper" or "lower")."""
    tf = pose.teeth[name]
    return rig.head.teeth[name].vertices @ tf[:3, :3].T + tf[:3, 3]


def vertex_normals(rig: Rig, skin: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals of the deformed skin (one sparse product)."""
    a = rig.edge_matrices[0] @ skin
    b = rig.edge_matrices[1] @ skin
    fn = np.empty_like(a)
    fn[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    fn[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    fn[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    n = rig.normal_matrix @ fn
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)


def feature_point_position(rig: Rig, pose: Pose, name: str) -> np.ndarray:
    """Where a skin feature point is in a pose (pupils: where the eyeball took it)."""
    fp = rig.head.points[name]
    if fp.vertex is not None:
        return pose.skin[fp.vertex]
    if fp.mesh and fp.mesh.startswith("eye_"):
        side = fp.mesh[4:]
        eye = rig.head.eyes[side]
        j = int(np.argmin(np.linalg.norm(eye.vertices - np.asarray(fp.position), axis=1)))
        return pose.eyes[side][j]
    return np.asarray(fp.position)
