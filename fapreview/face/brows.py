"""Eyebrows as a thin raised strip of geometry that rides on the skin under it.

Why geometry: the head's brows were only a colour band painted on the skin, which reads as a
flat smudge from the side; a strip standing up to a millimetre off the skin catches the light
like hair does and shows its edge in a three-quarter view. Each strip vertex is tied to the skin
triangle under it (barycentric coordinates, found once per head), so it follows every brow FAP
(31-38) exactly as the skin does, with nothing to rig.

The strip is fapreview's own, placed from the head's feature points: along the brow polyline
4.1-4.3-4.5 (4.2-4.4-4.6), 3 mm below to 4 mm above it, narrowing to 55 % at the outer end (the
band ``meshes/build_head.py`` paints, ``map_brow``), standing off the skin by up to 0.9 mm, dark
brown in the middle fading to the painted band's colour at its edges; its sizes and colour are chosen by eye,
not measured. No OpenGL here.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .falloff import smoothstep
from .mesh import Head

#: Points along each brow and across it.
ALONG, ACROSS = 30, 7
#: Below and above the brow line (metres) at its inner end, the outer end's share, the lift.
BELOW, ABOVE, OUTER_SHARE, LIFT = 0.003, 0.004, 0.55, 0.0009
HAIR_RGB = (0.12, 0.08, 0.06)
#: The strip's edge: the painted brow band's colour over the skin, so that the edge blends in.
EDGE_RGB = (0.30, 0.22, 0.17)


@dataclass(frozen=True, eq=False)
class BrowStrips:
    """Both brows as one mesh: per vertex the skin triangle under it, its barycentric
    coordinates and its lift; triangles; colours."""

    tri: np.ndarray  # (k,) skin triangle of each strip vertex
    bary: np.ndarray  # (k, 3)
    lift: np.ndarray  # (k,) metres off the skin
    faces: np.ndarray  # (m, 3)
    colors: np.ndarray  # (k, 4) uint8


@functools.lru_cache(maxsize=4)
def brow_strips(head: Head) -> BrowStrips | None:
    """The strips of a head that has all six brow points (None otherwise)."""
    from .teeth import closest_points

    chains = (("4.1", "4.3", "4.5"), ("4.2", "4.4", "4.6"))
    if not all(fp in head.points for chain in chains for fp in chain):
        return None
    pts: list[np.ndarray] = []
    lifts, cols, faces = [], [], []
    for chain in chains:
        p, lift, col = _strip(np.array([head.point(fp) for fp in chain]))
        faces.append(_grid(sum(len(x) for x in pts), chain[0] == "4.2"))
        pts.append(p)
        lifts.append(lift)
        cols.append(col)
    points = np.vstack(pts)
    front = np.nonzero(head.vertices[head.faces].mean(1)[:, 2] > points[:, 2].min() - 0.02)[0]
    q, t = closest_points(points, head.vertices[head.faces[front]])
    tri = front[t]
    bary = _barycentric(q, head.vertices[head.faces[tri]])
    colors = np.c_[np.round(np.vstack(cols) * 255), np.full(len(points), 255)].astype(np.uint8)
    return BrowStrips(tri, bary, np.concatenate(lifts), np.vstack(faces).astype(np.int32), colors)


def _strip(chain: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points (in the x-y plane of the brow line, z from the line; projected onto the skin
    later), lifts and colours of one brow's grid."""
    seg = np.linalg.norm(np.diff(chain, axis=0), axis=1)
    s = np.linspace(0.0, seg.sum(), ALONG)
    knots = np.r_[0.0, np.cumsum(seg)]
    line = np.stack([np.interp(s, knots, chain[:, k]) for k in range(3)], axis=1)
    share = 1.0 - (1.0 - OUTER_SHARE) * s / seg.sum()
    across = np.linspace(-1.0, 1.0, ACROSS)
    height = np.where(across < 0, BELOW * -across, ABOVE * across)  # metres from the line
    pts = line[:, None, :] + np.stack([np.zeros((ALONG, ACROSS)), height[None, :] * share[:, None],
                                       np.zeros((ALONG, ACROSS))], axis=2)
    core = 1.0 - smoothstep(np.abs(across), 0.55, 1.0)  # 1 in the middle, 0 at the edges
    taper = smoothstep(s / seg.sum(), 0.0, 0.08) * (1.0 - smoothstep(s / seg.sum(), 0.85, 1.0))
    lift = LIFT * (0.25 + 0.75 * core[None, :]) * (0.4 + 0.6 * taper[:, None])
    mix = (core[None, :] * (0.6 + 0.4 * taper[:, None]))[..., None]
    edge = np.array(EDGE_RGB)
    col = edge + (np.asarray(HAIR_RGB) - edge) * mix
    return pts.reshape(-1, 3), lift.reshape(-1), col.reshape(-1, 3)


def _grid(offset: int, mirrored: bool) -> np.ndarray:
    f = []
    for i in range(ALONG - 1):
        for j in range(ACROSS - 1):
            a = offset + i * ACROSS + j
            b, c, d = a + 1, a + ACROSS, a + ACROSS + 1
            f += [(a, c, b), (b, c, d)] if not mirrored else [(a, b, c), (b, d, c)]
    return np.array(f)


def _barycentric(q: np.ndarray, tri: np.ndarray) -> np.ndarray:
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    v0, v1, v2 = b - a, c - a, q - a
    d00, d01, d11 = (v0 * v0).sum(1), (v0 * v1).sum(1), (v1 * v1).sum(1)
    d20, d21 = (v2 * v0).sum(1), (v2 * v1).sum(1)
    den = np.maximum(d00 * d11 - d01 * d01, 1e-30)
    v = (d11 * d20 - d01 * d21) / den
    w = (d00 * d21 - d01 * d20) / den
    return np.c_[1.0 - v - w, v, w]


def strip_vertices(strips: BrowStrips, faces: np.ndarray, skin: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Where the strips' vertices are on a posed skin: on the skin under them, lifted along its
    normal."""
    corners = faces[strips.tri]  # (k, 3) skin vertices
    on = (skin[corners] * strips.bary[:, :, None]).sum(1)
    n = (normals[corners] * strips.bary[:, :, None]).sum(1)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    return on + strips.lift[:, None] * n
