"""Wrinkles driven by the FAPs that cause them: a shading texture composed per render.

Why a texture: the head has 4,242 vertices, its forehead rows 5-6 mm apart, too coarse for lines
a millimetre wide; the deformation cannot fold them (and must not: folds are what the mesh check
forbids). So each fold is a darkening pattern painted in a front projection of the face (the
forehead, the brows, the nose and the cheeks all face the camera) and weighted by the FAP values
that cause it, as FACS describes the wrinkles of its action units:

* **forehead lines** (AU1+2, the brows raised: FAPs 31-36 positive), per side;
* **the vertical furrow** between the brows (AU4, the brows squeezed together and lowered: 37/38
  positive, 31/32 negative);
* **nasolabial folds** (AU6+12, the cheeks lifted and the lip corners raised and pulled: 41/42,
  12/13 and 59/60 positive, 53/54 positive), per side;
* **the nose wrinkle** (AU9: the nose wings pulled up and out, the tip raised: 61/62 positive,
  63 positive, 64 either way), across the bridge and down its sides.

Every pattern is fapreview's own, placed from the head's feature points; the lines' number,
spacing (8 mm on the forehead), width (~1 mm) and darkness (at most 35 %) and the FAP value at
which a fold is fully drawn are chosen by eye, not measured. The texture is white (nothing) where
no FAP asks for a fold, and the renderer then draws no texture at all. No OpenGL here.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .falloff import smoothstep
from .mesh import Head

#: Texture side (pixels) and the face's box it covers (metres, x and y around 9.15's height).
SIZE = 256
HALF_WIDTH, BELOW, ABOVE = 0.075, 0.075, 0.115
#: Darkness of a fully drawn line.
DEPTH = 0.35
#: FAP value at which each driver draws its fold fully: (FAPs, sign, full value).
DRIVERS: Mapping[str, tuple[tuple[tuple[int, ...], int, float], ...]] = {
    "forehead_left": (((31, 33, 35), 1, 260.0),),
    "forehead_right": (((32, 34, 36), 1, 260.0),),
    "furrow": (((37, 38), 1, 140.0), ((31, 32), -1, 200.0)),
    "nasolabial_left": (((41,), 1, 300.0), ((12, 59), 1, 260.0), ((53,), 1, 180.0)),
    "nasolabial_right": (((42,), 1, 300.0), ((13, 60), 1, 260.0), ((54,), 1, 180.0)),
    "nose": (((61, 62), 1, 70.0), ((63,), 1, 160.0), ((64,), 0, 200.0)),
}


@dataclass(frozen=True, eq=False)
class WrinkleMaps:
    """A head's wrinkle patterns: ``uv`` (n, 2) per skin vertex, and per fold a (SIZE, SIZE)
    darkness in [0, 1]."""

    uv: np.ndarray
    patterns: Mapping[str, np.ndarray]


def intensities(values: Mapping[int, int]) -> dict[str, float]:
    """How fully (0-1) each fold is drawn for these FAP values: the strongest of its drivers,
    each the mean of its FAPs' values on the driving side over its full value."""
    out = {}
    for fold, drivers in DRIVERS.items():
        level = 0.0
        for faps, sign, full in drivers:
            vals = [values.get(f, 0) for f in faps]
            mean = float(np.mean([abs(v) if sign == 0 else max(sign * v, 0) for v in vals]))
            level = max(level, mean / full)
        out[fold] = min(level, 1.0)
    return out


def shade(maps: WrinkleMaps, values: Mapping[int, int]) -> np.ndarray | None:
    """The (SIZE, SIZE, 3) uint8 texture for these values, or None when no fold is drawn."""
    levels = {k: v for k, v in intensities(values).items() if v > 0.02}
    if not levels:
        return None
    dark = np.zeros((SIZE, SIZE), np.float32)
    for fold, level in levels.items():
        dark += level * maps.patterns[fold]
    tex = np.round(255 * (1.0 - DEPTH * np.clip(dark, 0.0, 1.0))).astype(np.uint8)
    # image rows run down the picture, the patterns' rows up the face: pyrender samples row 0 at v = 1
    return np.ascontiguousarray(np.repeat(tex[::-1, :, None], 3, axis=2))


@functools.lru_cache(maxsize=4)
def wrinkle_maps(head: Head) -> WrinkleMaps:
    """The patterns of a head (cached): every fold whose feature points the head has."""
    ref = head.point("9.15")
    v = head.vertices
    uv = np.c_[(v[:, 0] + HALF_WIDTH) / (2 * HALF_WIDTH), (v[:, 1] - (ref[1] - BELOW)) / (BELOW + ABOVE)]
    # the back of the head projects onto the face: it takes the texture's left or right border
    # instead (white), so the sides of the head blend from the face's patterns to nothing
    back = v[:, 2] < ref[2] - 0.09
    uv[back, 0] = (v[back, 0] > 0).astype(float)
    uv = np.clip(uv, 0.0, 1.0)
    xs = (np.arange(SIZE) + 0.5) / SIZE * 2 * HALF_WIDTH - HALF_WIDTH
    ys = (np.arange(SIZE) + 0.5) / SIZE * (BELOW + ABOVE) + ref[1] - BELOW
    gx, gy = np.meshgrid(xs, ys)  # row = v (up the face), column = u
    patterns = {}
    for side, sgn in (("left", 1.0), ("right", -1.0)):
        patterns[f"forehead_{side}"] = _forehead(head, gx, gy, side, sgn)
        patterns[f"nasolabial_{side}"] = _nasolabial(head, gx, gy, side, sgn)
    patterns["furrow"] = _furrow(head, gx, gy)
    patterns["nose"] = _nose(head, gx, gy)
    patterns = {k: p.astype(np.float32) for k, p in patterns.items()}
    return WrinkleMaps(uv.astype(np.float32), patterns)


def _line(d: np.ndarray, width: float = 0.0011) -> np.ndarray:
    """A soft line of darkness 1 where ``d`` (metres from it) is 0."""
    return np.exp(-((d / width) ** 2))


def _forehead(head: Head, gx, gy, side: str, sgn: float) -> np.ndarray:
    names = ("4.1", "4.3", "4.5") if side == "left" else ("4.2", "4.4", "4.6")
    pts = np.array([head.point(n) for n in names])
    order = np.argsort(pts[:, 0])
    y_brow = np.interp(gx, pts[order, 0], pts[order, 1])
    ax = sgn * gx
    out = np.zeros_like(gx)
    for k, offset in enumerate((0.010, 0.018, 0.026, 0.034)):
        out += (1.0 - 0.22 * k) * _line(gy - y_brow - offset - 0.002 * (ax / 0.04) ** 2)
    reach = smoothstep(ax, 0.003, 0.012) * (1.0 - smoothstep(ax, abs(pts[2, 0]) - 0.005, abs(pts[2, 0]) + 0.01))
    return out * reach


def _furrow(head: Head, gx, gy) -> np.ndarray:
    y0 = (head.point("4.1")[1] + head.point("4.2")[1]) / 2
    height = smoothstep(gy, y0 - 0.006, y0 - 0.002) * (1.0 - smoothstep(gy, y0 + 0.008, y0 + 0.016))
    lines = _line(np.abs(gx) - 0.0045) + 0.5 * _line(np.abs(gx) - 0.0095)
    return lines * height


def _nasolabial(head: Head, gx, gy, side: str, sgn: float) -> np.ndarray:
    wing, corner = ("9.1", "8.3") if side == "left" else ("9.2", "8.4")
    a = head.point(wing) + [sgn * 0.003, 0.001, 0.0]
    b = head.point(corner) + [sgn * 0.004, -0.004, 0.0]
    t = np.clip(((gx - a[0]) * (b[0] - a[0]) + (gy - a[1]) * (b[1] - a[1])) /
                ((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2), 0.0, 1.0)
    bow = sgn * 0.003 * np.sin(np.pi * t)  # the fold bows out towards the cheek
    d = np.hypot(gx - (a[0] + t * (b[0] - a[0]) + bow), gy - (a[1] + t * (b[1] - a[1])))
    return _line(d, 0.0013) * (1.0 - 0.5 * t) * smoothstep(t, 0.0, 0.08)


def _nose(head: Head, gx, gy) -> np.ndarray:
    top = (head.point("3.11")[1] + head.point("3.8")[1]) / 2 if "3.11" in head.points else head.point("9.3")[1] + 0.03
    tip = head.point("9.3")[1]
    out = np.zeros_like(gx)
    for k in range(2):  # across the bridge, below the eyes' inner corners
        y = top - 0.005 - 0.004 * k
        out += 0.8 * _line(gy - y - 0.002 * (gx / 0.008) ** 2) * (1.0 - smoothstep(np.abs(gx), 0.006, 0.010))
    for k in range(2):  # down the sides, slanting in towards the tip
        x0 = 0.0075 + 0.003 * k
        d = np.abs(gx) - x0 + 0.25 * (gy - (top - 0.008))
        height = smoothstep(gy, tip + 0.007, tip + 0.011) * (1.0 - smoothstep(gy, top - 0.009, top - 0.005))
        out += 0.6 * _line(d) * height
    return out
