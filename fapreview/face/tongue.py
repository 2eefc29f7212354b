"""A generated tongue, rigged to FAPs 43-47 (tongue tip and body, MPEG-4 feature points 6.1-6.4).

MakeHuman's export has no tongue, so FAPs 43-47 could not show. ``meshes/build_head.py`` calls
:func:`make_tongue` once (stored in ``head.npz`` as ``tongue_*``, its feature points in
``feature_points.json`` on mesh "tongue"); :func:`tongue_weights` and :func:`pose_tongue` move it
in every pose, after which it turns with the jaw like the lower teeth.

The shape is fapreview's own, sized from the lower arch it lies in (not measured): a tube of
rounded cross-sections from the tip (just behind the lower incisors, as MPEG-4's neutral face
wants: "tongue flat, horizontal, tip touching the boundary between upper and lower teeth") back
to the throat, its width following the space inside the lower teeth, its top 4 mm below the
lower incisors' edges. How each FAP moves it:

* 43 shift_tongue_tip, 44 raise_tongue_tip, 45 thrust_tongue_tip: the tip (6.1) moves by value x
  FAPU along the FAP's axis; the tongue behind it follows less and less, none from 60 % of its
  length on (a raised cosine along the tongue);
* 46 raise_tongue: the body round 6.2 (the top's middle) rises by value x MNS/1024; the tip and
  the root follow less (a raised cosine over half the length either side);
* 47 tongue_roll (angle units, concave upward): each side turns up about the tongue's midline by
  value x 1e-5 radians over the front two thirds, so the borders 6.3/6.4 rise and the tongue
  makes a U.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..core.faps import ANGLE_UNIT, FAPS
from .falloff import raised_cosine, smoothstep
from .mesh import vertex_normals

TONGUE_RGB = (0.60, 0.28, 0.30)
TONGUE_FAPS = (43, 44, 45, 46, 47)
#: Top of the tongue below the lower incisors' edges, and the gap kept to the teeth (metres).
TOP_BELOW_EDGE, TEETH_GAP = 0.004, 0.0008
#: Sections along the tongue and points round each.
SECTIONS, AROUND = 18, 20


@dataclass(frozen=True, eq=False)
class TongueRig:
    """Per-vertex weights of the tongue's FAPs (on the neutral tongue)."""

    tip: np.ndarray  # (k,) share of the tip's motion
    body: np.ndarray  # (k,) share of the body's rise
    roll: np.ndarray  # (k,) share of the roll
    midline_y: np.ndarray  # (k,) height of the midline the sides turn about


def make_tongue(lower_teeth: np.ndarray, y_edge: float, mw0: float) -> dict[str, np.ndarray]:
    """The tongue's ``{vertices, faces, normals, colors, s}`` (``s``: 0 at the tip, 1 at the
    root) inside the lower arch whose vertices are ``lower_teeth``; ``y_edge`` is the height of
    the lower incisors' edges."""
    z_front = _inner_front(lower_teeth) - TEETH_GAP
    length = 0.85 * mw0
    s = np.linspace(0.0, 1.0, SECTIONS)
    z = z_front - s * length
    width = np.array([_inner_half_width(lower_teeth, zz, mw0) for zz in z]) - TEETH_GAP
    width *= np.sqrt(np.sin(np.pi / 2 * np.clip(s / 0.18, 0.0, 1.0))) * 0.97 + 0.03
    top = y_edge - TOP_BELOW_EDGE - 0.002 * smoothstep(s, 0.5, 1.0)
    thick = 0.0035 + 0.006 * smoothstep(s, 0.0, 0.4)
    ang = np.linspace(0.0, 2 * np.pi, AROUND, endpoint=False)
    cx, cy = np.cos(ang), np.sin(ang)
    ex = np.sign(cx) * np.abs(cx) ** 0.6
    ey = np.sign(cy) * np.abs(cy) ** np.where(cy > 0, 0.35, 0.8)  # flat top, rounder underneath
    verts = []
    for k in range(SECTIONS):
        yc = top[k] - thick[k]
        verts.append(np.c_[width[k] * ex, yc + thick[k] * ey, np.full(AROUND, z[k])])
    v = np.vstack(verts)
    tip_cap = np.array([[0.0, top[0] - 0.6 * thick[0], z_front + 0.0004]])
    root_cap = np.array([[0.0, top[-1] - thick[-1], z[-1] - 0.003]])
    v = np.vstack([tip_cap, v, root_cap])
    faces = _tube_faces(SECTIONS, AROUND)
    sv = np.r_[0.0, np.repeat(s, AROUND), 1.0]
    if _volume(v, faces) < 0:
        faces = faces[:, ::-1].copy()
    shade = 1.0 - 0.35 * smoothstep(sv, 0.3, 1.0)
    colors = np.c_[np.round(np.outer(shade, TONGUE_RGB) * 255), np.full(len(v), 255)].astype(np.uint8)
    return {"vertices": v, "faces": faces, "normals": vertex_normals(v, faces), "colors": colors, "s": sv}


def _inner_front(lower: np.ndarray) -> float:
    """z of the lower incisors' lingual face on the midline."""
    mid = lower[np.abs(lower[:, 0]) < 0.003]
    return float(mid[:, 2].min())


def _inner_half_width(lower: np.ndarray, z: float, mw0: float) -> float:
    """Half the free width inside the lower arch at depth z (the nearest teeth to the midline)."""
    band = lower[np.abs(lower[:, 2] - z) < 0.003]
    band = band[np.abs(band[:, 0]) > 0.004]
    if not len(band):
        return 0.25 * mw0
    return float(np.abs(band[:, 0]).min())


def _tube_faces(sections: int, around: int) -> np.ndarray:
    f = []
    for j in range(around):  # the tip cap is vertex 0
        f.append((0, 1 + (j + 1) % around, 1 + j))
    for i in range(sections - 1):
        for j in range(around):
            a, b = 1 + i * around + j, 1 + i * around + (j + 1) % around
            c, d = a + around, b + around
            f += [(a, b, c), (b, d, c)]
    last = 1 + sections * around
    base = 1 + (sections - 1) * around
    for j in range(around):
        f.append((last, base + j, base + (j + 1) % around))
    return np.array(f, np.int32)


def _volume(v: np.ndarray, f: np.ndarray) -> float:
    t = v[f]
    return float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum())


def tongue_points(v: np.ndarray, s: np.ndarray) -> dict[str, list[float]]:
    """Feature points 6.1 (tip: the front-most vertex), 6.2 (the top's middle), 6.3 / 6.4 (the
    left / right border at a third of the length), as points on the tongue's mesh."""
    out = {"6.1": v[int(np.argmax(v[:, 2]))]}
    mid = np.nonzero(np.abs(s - s[np.argmin(np.abs(s - 0.5))]) < 1e-9)[0]
    out["6.2"] = v[mid[np.argmax(v[mid, 1])]]
    third = np.nonzero(np.abs(s - s[np.argmin(np.abs(s - 0.33))]) < 1e-9)[0]
    out["6.3"] = v[third[np.argmax(v[third, 0])]]
    out["6.4"] = v[third[np.argmin(v[third, 0])]]
    return {k: [float(c) for c in p] for k, p in out.items()}


def tongue_weights(vertices: np.ndarray, s: np.ndarray) -> TongueRig:
    """The weights of the tongue's FAPs over its neutral vertices (``s`` as :func:`make_tongue`)."""
    s62 = s[np.argmin(np.abs(s - 0.5))]  # the section of 6.2 (tongue_points)
    body = raised_cosine(np.abs(s - s62) / 0.5)
    tip = raised_cosine(s / 0.6)
    roll = 1.0 - smoothstep(s, 0.55, 0.8)
    return TongueRig(tip=tip, body=body, roll=roll, midline_y=vertices[:, 1].copy())


def pose_tongue(vertices: np.ndarray, rig: TongueRig, values: Mapping[int, int], units: Mapping[int, float]
                ) -> np.ndarray:
    """The tongue's vertices under FAPs 43-47 (``units``: model units per value of 43-46), before
    the jaw turns it."""
    v = vertices.copy()
    tip = np.zeros(3)
    for fap in (43, 44, 45):
        if values.get(fap):
            tip += values[fap] * units[fap] * np.asarray(FAPS[fap].axis, float)
    v += rig.tip[:, None] * tip
    if values.get(46):
        v[:, 1] += rig.body * values[46] * units[46]
    if values.get(47):
        lift = np.tan(values[47] * ANGLE_UNIT) * np.abs(vertices[:, 0])
        v[:, 1] += rig.roll * lift
    return v
