"""Gums for the generated teeth: a collar round the neck of every tooth, scalloped as gums are.

Why collars: the generated teeth (``teeth.py``) are separate crowns that used to float in the dark
mouth cavity, their necks bare, whenever the lower lip dropped below them (surprise, fear). Each
collar is a rounded box a little wider and thicker than its tooth, covering the tooth's neck and
reaching well past it towards the jaw, so that neighbouring collars merge into one pink band and
the teeth read as set in the jaw. The margin arcs away from the biting edge over the middle of
each tooth and reaches towards it between teeth (the papillae). Shape and colour are fapreview's
own choice by eye, not measured; sizes are in the tooth's own proportions.
"""

from __future__ import annotations

import numpy as np

from .mesh import vertex_normals
from .shapes import rounded_box

GUM_RGB = (0.76, 0.42, 0.43)
#: How much of the crown's height the gum covers at a tooth's middle and between teeth, for the
#: upper and the lower arch (the lower gums cover more: a dropped lower lip showed the whole
#: lower crowns as a tall fence).
COVER = {True: (0.10, 0.30), False: (0.20, 0.40)}
#: How far (in crown heights) a collar reaches past the neck: further for the lower arch, whose
#: gums must meet the floor of the mouth when the lower lip drops.
REACH = {True: 0.8, False: 1.3}
#: How much darker a collar is away from its margin (the lower gums lie in the lower lip's shadow:
#: lit like the upper ones, a dropped lip showed them as a bright pink band under a fence of teeth).
DARKEN = {True: 0.3, False: 0.5}
#: The collar's size against its tooth: along the arch, and labial-lingual.
WIDEN, THICKEN = 1.12, 1.18


def gum_arch(placed, upper: bool) -> dict[str, np.ndarray]:
    """``{vertices, faces, normals, colors}`` of one arch's gums from its fitted teeth (centre,
    tangent, outward normal, half-extents each, both sides)."""
    vs, fs, cs = [], [], []
    offset = 0
    for centre, tan, nrm, half in placed:
        reach = REACH[upper] * 2 * half[1]
        cover_middle, cover_papilla = COVER[upper]
        h = np.array([half[0] * WIDEN, (2 * half[1] * cover_papilla + reach) / 2, half[2] * THICKEN])
        v, f = rounded_box(h, rings=8, segments=14, exponent=0.45)
        v = _scallop(v, h, half, upper, cover_middle, cover_papilla)
        neck = centre[1] + (half[1] if upper else -half[1])  # the neck's height
        mid_y = neck + (1 if upper else -1) * (reach - 2 * half[1] * cover_papilla) / 2
        basis = np.stack([tan, [0.0, 1.0, 0.0], nrm])
        world = v @ basis + np.array([centre[0], mid_y, centre[2]]) + nrm * (0.15 * half[2])
        if np.linalg.det(basis) < 0:
            f = f[:, ::-1]
        vs.append(world)
        fs.append(f + offset)
        offset += len(v)
        depth = np.clip((v[:, 1] * (1 if upper else -1) / h[1] + 1) / 2, 0, 1)  # 0 at the margin
        cs.append(np.outer(1.0 - DARKEN[upper] * depth, GUM_RGB))
    v, f = np.vstack(vs), np.vstack(fs).astype(np.int32)
    colors = np.c_[np.round(np.vstack(cs) * 255), np.full(len(v), 255)].astype(np.uint8)
    return {"vertices": v, "faces": f, "normals": vertex_normals(v, f), "colors": colors}


def _scallop(v: np.ndarray, h: np.ndarray, half: np.ndarray, upper: bool, cover_middle: float,
             cover_papilla: float) -> np.ndarray:
    """Move the collar's crown-side end away from the biting edge over the tooth's middle (the
    margin arcs) and leave it reaching towards the edge at the sides (the papillae)."""
    toward_edge = -1.0 if upper else 1.0
    end = (v[:, 1] * toward_edge) / h[1]  # 1 at the end nearest the biting edge
    u = np.clip(np.abs(v[:, 0]) / h[0], 0.0, 1.0)
    recede = (cover_papilla - cover_middle) * 2 * half[1] * (1.0 - u ** 2)
    out = v.copy()
    out[:, 1] -= toward_edge * recede * np.clip(end, 0.0, 1.0) ** 2
    return out
