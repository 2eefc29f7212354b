"""Soft region masks over the skin: upper and lower lip, upper and lower lids, brows, cheeks, and
the left/right split.

Why masks: a zone's raised cosine alone would let an upper-lip FAP drag the lower lip (the two
lips touch), an upper-lid FAP the lower lid, and a left FAP the right side. Each mask is in [0, 1]
per skin vertex and soft at its edges, so that a region boundary never shows as a crease. The
contact arcs (``map_lip_contact``, ``map_lid_margin_*``, written by ``meshes/build_head.py``) give
the lids' and lips' real margins where a head has them; without them the masks fall back to
chords between feature points.
"""

from __future__ import annotations

import numpy as np

from .falloff import smoothstep
from .mesh import Head
from .zones import Zone

#: (inner corner, outer corner, upper lid's middle, lower lid's middle) of each eye.
EYE_POINTS = {"left": ("3.11", "3.7", "3.1", "3.3"), "right": ("3.8", "3.12", "3.2", "3.4")}


def masks(head: Head) -> dict[str, np.ndarray]:
    """Soft region masks in [0, 1] per skin vertex, by the names the zone table uses."""
    n = head.n_vertices
    m: dict[str, np.ndarray] = {"all": np.ones(n)}
    # the left/right split itself is the per-zone ramp (side_ramp); these only name the side
    m["side_left"] = np.ones(n)
    m["side_right"] = np.ones(n)
    jaw = jaw_map(head)
    m["jaw"] = smoothstep(jaw, 0.25, 0.6)
    m["lip_lower"] = smoothstep(jaw, 0.3, 0.6)
    m["lip_upper"] = 1.0 - m["lip_lower"]
    for side in ("left", "right"):
        m.update(_eye_masks(head, side, m[f"side_{side}"]))
    return m


def _eye_masks(head: Head, side: str, s: np.ndarray) -> dict[str, np.ndarray]:
    """The lids, the brow and the cheek of one eye."""
    v = head.vertices
    x, y = v[:, 0], v[:, 1]
    _, _, top, low = EYE_POINTS[side]
    chord = _corner_chord(head, side)
    if chord is None:
        chord = np.full(len(v), head.point(top)[1] - 0.4 * head.fapu0.IRISD0)
    above = smoothstep(y - chord, -0.0008, 0.0008)
    m = {f"lid_upper_{side}": above * s, f"lid_lower_{side}": (1.0 - above) * s}
    arc = contact_arc(head, f"lid_margin_{side}", -1.0)
    if arc is not None:
        # the lower lid's FAPs fade out within a lid gap above its margin instead of at the
        # corners' chord: at the canthi the upper lid rises a little with the lower one
        # rather than the skin tearing between them (the lid guard keeps them apart)
        y_low = arc_height(head, arc, x)
        gap = head.fapu0.IRISD0
        m[f"lid_lower_{side}"] = (1.0 - smoothstep(y - y_low, 0.0, 0.9 * gap)) * s
    brow_base = head.point(top)[1]
    m[f"brow_{side}"] = smoothstep(y - brow_base, 0.002, 0.009) * s
    lid_y = head.point(low)[1] if low in head.points else brow_base - head.fapu0.IRISD0
    m[f"cheek_{side}"] = smoothstep(lid_y - y, 0.001, 0.007) * s
    return m


def _corner_chord(head: Head, side: str) -> np.ndarray | None:
    """Height per vertex of the straight line between an eye's corners (flat beyond them), or
    None when the head lacks either corner."""
    inner, outer, _, _ = EYE_POINTS[side]
    if not all(fp in head.points for fp in (inner, outer)):
        return None
    a, b = head.point(inner), head.point(outer)
    t = np.clip((head.vertices[:, 0] - a[0]) / (b[0] - a[0]), 0.0, 1.0)
    return a[1] + t * (b[1] - a[1])


def upper_lid_mask(head: Head, side: str) -> np.ndarray:
    """1 on the upper lid (above the chord between the eye's corners, within the eye's width),
    0 elsewhere, soft at the edges: the region the lid guard may push up."""
    inner, outer, top, _ = EYE_POINTS[side]
    v = head.vertices
    chord = _corner_chord(head, side)
    if chord is None:
        return smoothstep(v[:, 1] - head.point(top)[1], -0.005, -0.003)
    lo, hi = sorted((head.point(inner)[0], head.point(outer)[0]))
    within = smoothstep(v[:, 0], lo - 0.004, lo) * (1.0 - smoothstep(v[:, 0], hi, hi + 0.004))
    return smoothstep(v[:, 1] - chord, -0.0008, 0.0008) * within


def side_ramp(head: Head, zone: Zone) -> np.ndarray:
    """A left/right mask that crosses the midline smoothly, from 1 at ``ramp`` on the feature
    point's side to 0 at ``ramp`` on the other: the same FAP on both sides then moves the
    midline as much as either side, with no fold, and one side's FAP leaves the other side
    (past the ramp) alone. 1 everywhere for midline feature points."""
    px = head.point(zone.fp)[0]
    if abs(px) < 1e-4:
        return np.ones(head.n_vertices)
    ramp = side_ramp_width(px)
    return smoothstep(np.sign(px) * head.vertices[:, 0], -ramp, ramp)


def side_ramp_width(px: float) -> float:
    """Half-width (metres) of the midline crossing of a side FAP whose point is at x = ``px``:
    0.4 x the point's distance from the midline, at least 3 mm."""
    return max(0.003, 0.4 * abs(px))


def jaw_map(head: Head) -> np.ndarray:
    """The jaw's weight per vertex: the head's own map if it has one, else a geometric guess
    (below the lip corners, fading over a third of the mouth-nose distance), so that a
    laboratory's head without maps still opens its mouth."""
    if "jaw" in head.maps:
        return np.asarray(head.maps["jaw"])
    y_mouth = (head.point("2.2")[1] + head.point("2.3")[1]) / 2 if "2.3" in head.points else head.point("2.2")[1]
    return 1.0 - smoothstep(head.vertices[:, 1], y_mouth - 0.3 * head.fapu0.MNS0, y_mouth)


def contact_arc(head: Head, key: str, sign: float) -> np.ndarray | None:
    """Vertices of a contact arc (``map_<key>`` == sign), sorted by x; None if the head lacks it."""
    if key not in head.maps:
        return None
    idx = np.nonzero(np.asarray(head.maps[key]) * sign > 0.5)[0]
    if len(idx) < 2:
        return None
    return idx[np.argsort(head.vertices[idx, 0])]


def arc_height(head: Head, arc: np.ndarray, x: np.ndarray) -> np.ndarray:
    """y of an arc at each x (piecewise linear; its end heights beyond its ends)."""
    return np.interp(x, head.vertices[arc, 0], head.vertices[arc, 1])
