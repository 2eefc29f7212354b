"""The lips as two bands between their contours: how the skin of the mouth follows the lip FAPs.

Why bands: each lip is a strip of red between its inner contour (group 2: 2.2-2.9, the lips'
meeting line) and its outer one (group 8: 8.1-8.8, the vermilion border), and the FAPs say where
points of both contours go. A raised cosine per point (Xface's way, and this head's until
fapreview 0.1) cannot see the strip: two FAPs that bring the contours together squeezed some rows
of red more than others until they folded, and the head had to refuse the values (anger's thinned
lips, disgust's raised upper lip). Here the motion is built the way the strip is made:

* **along each contour** a smooth curve through its five points (a corner, a mid point, the
  middle, a mid point, the other corner; a cubic Hermite spline, each point's tangent from its
  neighbours), so each point moves exactly by its FAP and the contour between them has no corner
  (the V of a lone midpoint is :mod:`fapreview.face.fill`'s);
* **across the red** the inner and the outer curve mixed by the vertex's place between the two
  contours (linear), so every row of the red is squeezed or stretched alike and keeps its order
  as long as the contours do;
* **beyond the outer contour** the outer curve fades: above the upper lip to nothing at the base
  of the nose; below the lower lip to the chin boss (2.10), where depress_chin (FAP 18) takes over,
  its weight the complement, so the skin between lip and chin is compressed evenly (it folded);
* **inside the mouth** the lip's inner wall follows its inner contour, less and less deeper in;
* **beyond the corners** the corners' FAPs reach into the cheek and the nasolabial region as far as
  MakeHuman's CC0 ``mouth-corner-puller`` unit moves the skin (``map_corner_puller``).

The horizontal corner FAPs (6, 7, 53, 54) stretch each contour evenly from the middle (which does
not move sideways) to the corner. No OpenGL here; the weights are folded into the rig's matrix.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from .falloff import raised_cosine, smoothstep
from .mesh import Head
from .regions import contact_arc, side_ramp
from .zones import ZONES

#: Each contour's feature points from the right corner to the left one, with the vertical FAP of
#: each: (lip, contour) -> ((point, FAP), ...).
#: Each outer contour also passes through a node straight above (below) its inner corner, moved
#: by the inner corner's FAP: there the lips meet and the red is thinnest, so the vermilion border
#: goes where the lips' meeting point goes, and only lateral of it towards its own corner (Greta's
#: corner values move the outer corner 1.6-2 times as far as the inner one, which otherwise turned
#: the red inside out beside the corner).
CONTOURS: Mapping[tuple[str, str], tuple[tuple[str, int], ...]] = {
    ("upper", "inner"): (("2.5", 13), ("2.7", 9), ("2.2", 4), ("2.6", 8), ("2.4", 12)),
    ("upper", "outer"): (("8.4", 60), ("2.5", 13), ("8.6", 56), ("8.1", 51), ("8.5", 55), ("2.4", 12),
                         ("8.3", 59)),
    ("lower", "inner"): (("2.5", 13), ("2.9", 11), ("2.3", 5), ("2.8", 10), ("2.4", 12)),
    ("lower", "outer"): (("8.4", 60), ("2.5", 13), ("8.8", 58), ("8.2", 52), ("8.7", 57), ("2.4", 12),
                         ("8.3", 59)),
}
#: The horizontal corner FAPs: (FAP, contour, side) with side +1 the face's left.
STRETCH: tuple[tuple[int, str, int], ...] = ((6, "inner", 1), (7, "inner", -1), (53, "outer", 1),
                                              (54, "outer", -1))
#: The outer corners' FAPs, which also move the cheek round their corner (the inner corners' stay
#: on the lips: the skin round the mouth follows the visible corner).
CORNERS = (59, 60)
STRETCH_CORNERS = (53, 54)
#: The thinnest the red is taken to be where the contours meet at the corners (metres): below it
#: a vertex's place across the red would be undefined.
MIN_RED = 0.0012
#: How deep behind its contour (metres) the lip's inner wall still follows it fully, and where it
#: no longer does.
WALL_FULL, WALL_NONE = 0.002, 0.010
CHIN_FAP = 18


#: The share of the central-difference tangent the lip curves keep at their points (a cardinal
#: spline's tension): 0, a smoothstep from point to point. Full tangents (Catmull-Rom) overshot
#: between a point and its neighbour when both dropped nearly alike (surprise's 5 and 10: the lip
#: bulged 1.3 mm past both, a sharp ridge at its middle), half of them still by 0.9 mm; the flat
#: steps zero tangents leave at each point fall between the lip's vertices on this head.
TANGENT = 0.0


def hermite_basis(nodes: np.ndarray, x: np.ndarray, flat: int | None = None) -> np.ndarray:
    """(len(nodes), len(x)) weights of the cubic Hermite spline through ``nodes`` (ascending),
    tangents TANGENT times the central differences (one-sided at the ends, 0 at node ``flat``): row
    j is the curve through the unit value at node j, so any curve through values p at the nodes is
    ``p @ basis``. Held flat beyond the end nodes. The middle of the mouth is ``flat``: a tangent
    there from one side's FAP would swing the other side of the lip the other way."""
    k = len(nodes)
    xq = np.clip(x, nodes[0], nodes[-1])
    eye = np.eye(k)
    tangent = np.zeros((k, k))
    for i in range(k):
        if i == flat:
            continue
        lo, hi = max(i - 1, 0), min(i + 1, k - 1)
        tangent[:, i] = TANGENT * (eye[:, hi] - eye[:, lo]) / (nodes[hi] - nodes[lo])
    seg = np.clip(np.searchsorted(nodes, xq, side="right") - 1, 0, k - 2)
    x0, x1 = nodes[seg], nodes[seg + 1]
    h = x1 - x0
    t = (xq - x0) / h
    h00, h10, h01, h11 = 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2
    return (eye[:, seg] * h00 + tangent[:, seg] * (h10 * h) + eye[:, seg + 1] * h01
            + tangent[:, seg + 1] * (h11 * h))


def _arc(head: Head, lip: str, contour: str) -> np.ndarray | None:
    key = "lip_contact" if contour == "inner" else "lip_outer"
    return contact_arc(head, key, 1.0 if lip == "upper" else -1.0)


def has_lip_bands(head: Head) -> bool:
    """Whether the head has what the bands need: both contours' arcs and all their points."""
    points = {fp for nodes in CONTOURS.values() for fp, _ in nodes} | {"2.10", "9.15"}
    return all(fp in head.points for fp in points) and all(
        _arc(head, lip, c) is not None for lip, c in CONTOURS)


class _Lip:
    """One lip's geometry: its contours' heights and corners per vertex, and each vertex's place
    across its red (0 inner contour, 1 outer contour, > 1 beyond it)."""

    def __init__(self, head: Head, lip: str) -> None:
        v = head.vertices
        x, y = v[:, 0], v[:, 1]
        self.sign = 1.0 if lip == "upper" else -1.0  # outward from the mouth
        inner, outer = _arc(head, lip, "inner"), _arc(head, lip, "outer")
        assert inner is not None and outer is not None
        self.y_in = np.interp(x, v[inner, 0], v[inner, 1])
        self.z_in = np.interp(x, v[inner, 0], v[inner, 2])
        self.y_out = np.interp(x, v[outer, 0], v[outer, 1])
        red = np.maximum(self.sign * (self.y_out - self.y_in), MIN_RED)
        self.s = self.sign * (y - self.y_in) / red
        nodes = {c: CONTOURS[(lip, c)] for c in ("inner", "outer")}
        self.corner = {c: float(head.point(nodes[c][-1][0])[0]) for c in nodes}
        # between the inner and the outer corner the contours meet and cross: there a vertex's
        # place across the red is its place between the two corners
        past = np.clip((np.abs(x) - self.corner["inner"]) / (self.corner["outer"] - self.corner["inner"]), 0.0, 1.0)
        self.s = np.maximum(self.s, past)
        self.across = np.clip(self.s, 0.0, 1.0)
        xc = self.corner["inner"] + self.across * (self.corner["outer"] - self.corner["inner"])
        self.u = x / xc
        self.basis = {}
        for c, pts in nodes.items():
            knots = np.array([head.point(fp)[0] for fp, _ in pts]) / self.corner[c]
            self.basis[c] = hermite_basis(knots, self.u, flat=len(pts) // 2)
        self.faps = {c: [f for _, f in pts] for c, pts in nodes.items()}


def lip_weights(head: Head, mk: Mapping[str, np.ndarray]) -> dict[int, np.ndarray]:
    """Per vertical lip FAP (4, 5, 8-13, 51, 52, 55-60) and depress_chin (18) its weight per
    vertex, by the bands of the module docstring."""
    v = head.vertices
    interior = np.asarray(head.maps.get("mouth_interior", np.zeros(head.n_vertices))) > 0
    front = smoothstep(v[:, 2], head.point("2.4")[2] - 0.03, head.point("2.4")[2] - 0.015)
    out: dict[int, np.ndarray] = {}
    chin = np.zeros(head.n_vertices)
    for lip, share in (("upper", mk["lip_upper"]), ("lower", mk["lip_lower"])):
        geo = _Lip(head, lip)
        beyond = _beyond(head, geo, lip)
        wall = 1.0 - smoothstep(geo.z_in - v[:, 2], WALL_FULL, WALL_NONE)
        reach = np.where(interior, wall, np.where(geo.s > 1.0, beyond, 1.0))
        lateral = _lateral(head, geo)
        for c in ("inner", "outer"):
            mix = (1.0 - geo.across) if c == "inner" else geo.across
            mix = np.where(interior, 1.0 if c == "inner" else 0.0, mix)
            for j, fap in enumerate(geo.faps[c]):
                w = geo.basis[c][j] * mix * reach * lateral * share * front
                out[fap] = out.get(fap, 0.0) + w
        if lip == "lower":
            above_boss = v[:, 1] >= head.point("2.10")[1]
            chin = (1.0 - beyond) * (geo.s > 1.0) * above_boss * lateral * share * front
    _corner_reach(head, out, CORNERS)
    out[CHIN_FAP] = _chin(head, chin)
    return out


def _beyond(head: Head, geo: _Lip, lip: str) -> np.ndarray:
    """How much of the outer contour's motion the skin beyond it takes: 1 at the contour, 0 at
    the base of the nose (upper lip) or at the chin boss's height (lower lip), falling half
    linearly, half smoothly (no crease where it ends)."""
    y = head.vertices[:, 1]
    end = head.point("9.15")[1] if lip == "upper" else head.point("2.10")[1]
    reach = np.maximum(geo.sign * (end - geo.y_out), 0.006)
    t = np.clip(geo.sign * (y - geo.y_out) / reach, 0.0, 1.0)
    return 1.0 - (0.5 * t + 0.5 * smoothstep(t, 0.0, 1.0))


def _lateral(head: Head, geo: _Lip) -> np.ndarray:
    """1 between the corners, fading beyond them over half a mouth width."""
    past = np.abs(geo.u) - 1.0
    return 1.0 - smoothstep(past, 0.0, 0.5)


def _corner_reach(head: Head, out: dict[int, np.ndarray], corners: Sequence[int]) -> None:
    """Each outer corner FAP also moves the cheek and the nasolabial region round its corner (the
    corner's envelope), in what the other FAPs of the family leave of the skin, so every other
    point keeps its own FAP exactly."""
    total = sum(out.values())
    for fap in corners:
        free = np.clip(1.0 - (total - out[fap]), 0.0, 1.0)
        out[fap] = np.maximum(out[fap], corner_envelope(head, fap) * free)


def corner_envelope(head: Head, fap: int) -> np.ndarray:
    """How far a lip corner's motion reaches round it: a raised cosine over half a mouth width,
    widened to where MakeHuman's mouth-corner-puller unit moves the skin, cut to 0 at the zone's
    radius, on the corner's own side."""
    zone = ZONES[fap]
    v = head.vertices
    p = head.point(zone.fp)
    dist = np.linalg.norm(v - p, axis=1)
    radius = zone.radius * head.fapu0.MW0
    env = raised_cosine(dist / (0.5 * head.fapu0.MW0))
    if "corner_puller" in head.maps:
        env = np.maximum(env, np.asarray(head.maps["corner_puller"]))
    return env * (1.0 - smoothstep(dist, 0.7 * radius, radius)) * side_ramp(head, zone)


def _chin(head: Head, between: np.ndarray) -> np.ndarray:
    """depress_chin's weight: the complement of the lower lip's fade between its outer contour
    and the chin boss, then a raised cosine from 2.10 down to the bottom of the chin (2.1)."""
    v = head.vertices
    p = head.point("2.10")
    below_len = max(p[1] - head.point("2.1")[1], 0.006) if "2.1" in head.points else 0.015
    width = 0.45 * head.fapu0.MW0
    across = raised_cosine(np.abs(v[:, 0]) / width)
    front = smoothstep(v[:, 2], p[2] - 0.03, p[2] - 0.015)
    below = raised_cosine(np.maximum(p[1] - v[:, 1], 0.0) / below_len) * (v[:, 1] <= p[1])
    return np.maximum(between * across, below * across * front)


def stretch_weights(head: Head, mk: Mapping[str, np.ndarray]) -> dict[int, np.ndarray]:
    """Per horizontal corner FAP (6, 7, 53, 54) its weight: 0 at the middle of the mouth, rising
    evenly to 1 at its corner along its contour (mixed across the red as the vertical FAPs are),
    then the corner's envelope into the cheek."""
    v = head.vertices
    interior = np.asarray(head.maps.get("mouth_interior", np.zeros(head.n_vertices))) > 0
    front = smoothstep(v[:, 2], head.point("2.4")[2] - 0.03, head.point("2.4")[2] - 0.015)
    out: dict[int, np.ndarray] = {fap: np.zeros(head.n_vertices) for fap, _, _ in STRETCH}
    for lip, share in (("upper", mk["lip_upper"]), ("lower", mk["lip_lower"])):
        geo = _Lip(head, lip)
        beyond = _beyond(head, geo, lip)
        wall = 1.0 - smoothstep(geo.z_in - v[:, 2], WALL_FULL, WALL_NONE)
        reach = np.where(interior, wall, np.where(geo.s > 1.0, beyond, 1.0)) * _lateral(head, geo)
        for fap, contour, side in STRETCH:
            mix = (1.0 - geo.across) if contour == "inner" else geo.across
            mix = np.where(interior, 1.0 if contour == "inner" else 0.0, mix)
            ramp = np.clip(side * geo.u, 0.0, 1.0)
            out[fap] += ramp * mix * reach * share * front
    _corner_reach(head, out, STRETCH_CORNERS)
    return out


__all__: Sequence[str] = (
    "corner_envelope",
    "has_lip_bands",
    "hermite_basis",
    "lip_weights",
    "stretch_weights",
)
