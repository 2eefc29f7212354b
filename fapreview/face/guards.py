"""Guards that undo what independent zones cannot see: lips or lids crossing, skin inside an eye.

Each FAP's zone moves the skin on its own, so two FAPs can together push the lower lip above the
upper one, a lower lid over its upper lid, or a raised cheek through the eyeball. The guards run
after the zones in every pose: the ordering guards keep each upper arc above its lower arc, the
eye guards keep skin that was outside an eyeball outside it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from .falloff import raised_cosine
from .mesh import Head
from .regions import contact_arc, upper_lid_mask

#: Skin this close to an eyeball's surface (metres) is guarded.
EYE_GUARD_REACH = 0.012
#: How far outside the ball (metres) guarded skin that was further out is kept.
EYE_GUARD_MARGIN = 0.0006


@dataclass(frozen=True, eq=False)
class OrderGuard:
    """Keeps one arc above another (upper lip over lower lip, upper lid over lower lid).

    ``upper``/``lower`` are paired vertices (same x in the neutral face); where a pose puts a
    lower one higher than its partner minus ``gap``, the overlap is undone by moving the two
    apart, each in proportion to how far the *other* one was driven: the arc a FAP pushes keeps
    its place (its feature point stays exact) and the passive arc yields, as a lip pressed
    against the other pushes it; "driven" counts only motion towards the other arc. The correction spreads smoothly to the skin round each arc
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
        """Separate the arcs in ``skin`` (in place, also returned)."""
        over = skin[self.lower, 1] - skin[self.upper, 1] + self.gap
        if not (over > 0).any():
            return skin
        # how far each arc was driven towards the other: the one that pushes keeps its place, the
        # one pushed (or moving away, but less) yields (an upper lip raised less than the lower lip
        # is raised is pushed up by it; it used to share the overlap by how far each had moved)
        du = np.maximum(neutral[self.upper, 1] - skin[self.upper, 1], 0.0)
        dl = np.maximum(skin[self.lower, 1] - neutral[self.lower, 1], 0.0)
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


class EyeGuard(NamedTuple):
    """The skin vertices near one eyeball, the least distance from its centre each must keep,
    and the ball's radius."""

    near: np.ndarray
    floor: np.ndarray
    radius: float


def order_guards(head: Head, mk: Mapping[str, np.ndarray]) -> tuple[OrderGuard, ...]:
    """The lips' guard, each lip's vermilion guard (its outer contour stays outside its inner
    one) and each eye's lid guard, for the arcs this head has."""
    up_lip, lo_lip = mk["lip_upper"], mk["lip_lower"]
    inner_up, inner_lo = contact_arc(head, "lip_contact", +1.0), contact_arc(head, "lip_contact", -1.0)
    outer_up, outer_lo = (_within(head, contact_arc(head, "lip_outer", s), inner) for s, inner in
                          ((+1.0, inner_up), (-1.0, inner_lo)))
    order = [arc_guard(head, "vermilion_upper", outer_up, inner_up, up_lip, up_lip, VERMILION_GAP, 0.004),
             arc_guard(head, "vermilion_lower", inner_lo, outer_lo, lo_lip, lo_lip, VERMILION_GAP, 0.004),
             order_guard(head, "lips", "lip_contact", up_lip, lo_lip, 0.0, 0.006)]
    for side in ("left", "right"):
        upper = upper_lid_mask(head, side)
        order.append(order_guard(head, f"lids_{side}", f"lid_margin_{side}", upper, 1.0 - upper,
                                 0.0003, 0.004))
    return tuple(g for g in order if g is not None)


def _within(head: Head, arc: np.ndarray | None, inner: np.ndarray | None) -> np.ndarray | None:
    """The vertices of an outer lip arc that lie over the inner arc (between its corners): beyond
    them the outer contour has no inner partner to keep apart from."""
    if arc is None or inner is None:
        return None
    reach = np.abs(head.vertices[inner, 0]).max()
    return arc[np.abs(head.vertices[arc, 0]) < reach]


#: The least height (metres) each lip's red keeps between its outer and inner contour: a profile
#: pushing the outer contour past the inner one (anger's AU23) thins the lip to this instead of
#: turning it inside out.
VERMILION_GAP = 0.0012


def order_guard(head: Head, name: str, key: str, region_upper: np.ndarray, region_lower: np.ndarray,
                gap: float, radius: float) -> OrderGuard | None:
    """The guard of one contact arc (``map_<key>``: +1 its upper vertices, -1 its lower ones)."""
    return arc_guard(head, name, contact_arc(head, key, +1.0), contact_arc(head, key, -1.0),
                     region_upper, region_lower, gap, radius)


def arc_guard(head: Head, name: str, up: np.ndarray | None, lo: np.ndarray | None, region_upper: np.ndarray,
              region_lower: np.ndarray, gap: float, radius: float) -> OrderGuard | None:
    """Pairs of an upper and a lower arc's vertices (nearest x, both ways) and their spreads."""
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
    u_unique, u_inv = np.unique(u_idx, return_inverse=True)
    l_unique, l_inv = np.unique(l_idx, return_inverse=True)
    return OrderGuard(name, u_idx, l_idx, g, _spread(v, u_unique, region_upper, radius),
                      _spread(v, l_unique, region_lower, radius), u_inv, l_inv)


def _spread(v: np.ndarray, anchors: np.ndarray, region: np.ndarray, radius: float) -> sp.csr_matrix:
    """(n, anchors) weights carrying a push at each anchor to the skin within ``radius`` of the
    arc and inside ``region``: inverse-square shares, exactly 1 at an anchor itself."""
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


def eye_guards(head: Head) -> dict[str, EyeGuard]:
    """Per eyeball, the skin that starts outside the ball but within reach of it."""
    guard = {}
    for side, eye in head.eyes.items():
        r0 = np.linalg.norm(head.vertices - eye.centre, axis=1)
        near = np.nonzero((r0 >= eye.radius) & (r0 < eye.radius + EYE_GUARD_REACH))[0]
        guard[side] = EyeGuard(near, np.minimum(r0[near], eye.radius + EYE_GUARD_MARGIN), eye.radius)
    return guard


def keep_outside_eyes(skin: np.ndarray, head: Head, guards: Mapping[str, EyeGuard]) -> None:
    """Push guarded skin that a pose moved into an eyeball back onto its floor (in place): a
    raised cheek or a closing lid slides over the ball instead of cutting through it."""
    for side, (near, floor, _) in guards.items():
        c = head.eyes[side].centre
        d = skin[near] - c
        r = np.linalg.norm(d, axis=1)
        inside = r < floor
        if inside.any():
            idx = near[inside]
            skin[idx] = c + d[inside] * (floor[inside] / np.maximum(r[inside], 1e-12))[:, None]
