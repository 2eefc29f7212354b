"""Wrinkles driven by the FAPs that cause them: a shading texture composed per render.

Why a texture: the head has 4,242 vertices, its forehead rows 5-6 mm apart, too coarse for lines
a millimetre wide; the deformation cannot fold them (and must not: folds are what the mesh check
forbids). So each fold is a darkening pattern painted in a front projection of the face (the
forehead, the brows, the nose and the cheeks all face the camera) and weighted by the FAP values
that cause it, as FACS describes the wrinkles of its action units:

* **forehead lines** (AU1+2, the brows raised: FAPs 31-36 positive), per side: four uneven,
  gently waving lines that break up along their length (evenly spaced, even grooves read as
  engraved);
* **the vertical furrow** between the brows (AU4, the brows squeezed together and lowered: 37/38
  positive, 31/32 negative);
* **nasolabial folds** (AU12's lip corners raised, 12/13 and 59/60 positive, and
  AU10's upper lip raised, 4/8/9 negative), per side, from beside the nose's wing to beside the
  lip's corner, deepest by the wing and ending at the corner's height (they ran down to the jaw,
  and a cheek lift alone drew them, so surprise and fear-1, which lift the cheeks a little, had
  them: FACS gives the furrow to AU10, 11 and 12, not to AU6);
* **the nose wrinkle** (AU9: the nose tip raised, 63 positive, the wings pulled, 61/62, 64 either
  way): short oblique lines on the nose's upper sides, none across the bridge (two bars across
  and two down the sides read as the box of a pair of glasses).

Every pattern is fapreview's own, placed from the head's feature points; the lines' number,
spacing (7-9 mm on the forehead), width (~1.3 mm) and darkness (at most 35 %) and the FAP value at
which a fold is fully drawn are chosen by eye, not measured. The texture is white (nothing) where
no FAP asks for a fold, and the renderer then draws no texture at all; it textures only the
triangles a drawn fold reaches (:func:`fold_reach`). No OpenGL here.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .falloff import smoothstep
from .mesh import Head
from .featurepoints import brow_points

#: Texture side (pixels) and the face's box it covers (metres, x and y around 9.15's height).
SIZE = 256
HALF_WIDTH, BELOW, ABOVE = 0.075, 0.075, 0.115
#: Darkness of a fully drawn line.
DEPTH = 0.35
#: How each driver draws its fold: (FAPs, sign, the value where the fold starts, where it is full);
#: the fold's level is the mean of its FAPs' values on the driving side between the two.
DRIVERS: Mapping[str, tuple[tuple[tuple[int, ...], int, float, float], ...]] = {
    "forehead_left": (((31, 33, 35), 1, 0.0, 260.0),),
    "forehead_right": (((32, 34, 36), 1, 0.0, 260.0),),
    "furrow": (((37, 38), 1, 0.0, 140.0), ((31, 32), -1, 0.0, 200.0)),
    # the upper lip's own raise (AU10) deepens the furrow only past 3 mm: the jaw's drop raises it
    # a little too (Greta's AU26/AU27), with no furrow
    "nasolabial_left": (((12, 59), 1, 0.0, 260.0), ((4, 8), -1, 150.0, 450.0)),
    "nasolabial_right": (((13, 60), 1, 0.0, 260.0), ((4, 9), -1, 150.0, 450.0)),
    "nose": (((63,), 1, 0.0, 160.0), ((61, 62), 1, 0.0, 240.0), ((64,), 0, 0.0, 200.0)),
}


@dataclass(frozen=True, eq=False)
class WrinkleMaps:
    """A head's wrinkle patterns: ``uv`` (n, 2) per skin vertex, and per fold a (SIZE, SIZE)
    darkness in [0, 1]."""

    uv: np.ndarray
    patterns: Mapping[str, np.ndarray]


def intensities(values: Mapping[int, int]) -> dict[str, float]:
    """How fully (0-1) each fold is drawn for these FAP values: the strongest of its drivers,
    each the mean of its FAPs' values on the driving side, from its start to its full value."""
    out = {}
    for fold, drivers in DRIVERS.items():
        level = 0.0
        for faps, sign, start, full in drivers:
            vals = [values.get(f, 0) for f in faps]
            mean = float(np.mean([abs(v) if sign == 0 else max(sign * v, 0) for v in vals]))
            level = max(level, (mean - start) / (full - start))
        out[fold] = float(np.clip(level, 0.0, 1.0))
    return out


#: A fold drawn below this level is left out (its lines would be invisible).
DRAWN = 0.02


def drawn_folds(values: Mapping[int, int]) -> dict[str, float]:
    """The folds these values draw and their levels (those above :data:`DRAWN`)."""
    return {k: v for k, v in intensities(values).items() if v > DRAWN}


def texture(maps: WrinkleMaps, levels: Mapping[str, float]) -> np.ndarray | None:
    """The (SIZE, SIZE, 3) uint8 texture of folds drawn at these levels, or None for none."""
    if not levels:
        return None
    dark = np.zeros((SIZE, SIZE), np.float32)
    for fold, level in levels.items():
        dark += level * maps.patterns[fold]
    tex = np.round(255 * (1.0 - DEPTH * np.clip(dark, 0.0, 1.0))).astype(np.uint8)
    # image rows run down the picture, the patterns' rows up the face: pyrender samples row 0 at v = 1
    return np.ascontiguousarray(np.repeat(tex[::-1, :, None], 3, axis=2))


def fold_reach(maps: WrinkleMaps, uv: np.ndarray, faces: np.ndarray) -> dict[str, np.ndarray]:
    """Per fold, which of these triangles (``uv`` per vertex) its pattern can darken: (m,) bool.

    Why: sampling the texture costs llvmpipe about 6 ms a 512 px frame over the whole face, and
    the folds cover a few per cent of it, so the renderer draws the triangles that no drawn fold
    reaches without the texture. A triangle is out of a fold's reach when every texel a linear
    sampler can read for it (its uv box and one texel round it, wrapping at the borders as the
    sampler repeats) is so faint in that fold that all the folds together, each at full level,
    stay under half a step of 255: there the texture is exactly white, and an untextured
    triangle is drawn the same.
    """
    faint = 0.45 / (255.0 * DEPTH * max(1, len(maps.patterns)))
    corner = uv[faces] * SIZE - 0.5  # texel coordinates of each triangle's corners: (m, 3, 2)
    pad = 3
    lo = np.floor(corner.min(axis=1)).astype(int) - 1 + pad
    hi = np.floor(corner.max(axis=1)).astype(int) + 2 + pad
    lo, hi = np.clip(lo, 0, SIZE + 2 * pad - 1), np.clip(hi, 0, SIZE + 2 * pad - 1) + 1
    out = {}
    for fold, pattern in maps.patterns.items():
        seen = np.pad(pattern >= faint, pad, mode="wrap")  # rows are v, columns u
        table = np.zeros((seen.shape[0] + 1, seen.shape[1] + 1), np.int32)
        table[1:, 1:] = seen.cumsum(axis=0).cumsum(axis=1)
        (u0, v0), (u1, v1) = lo.T, hi.T
        out[fold] = (table[v1, u1] - table[v0, u1] - table[v1, u0] + table[v0, u0]) > 0
    return out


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
    """Four lines above the brow, unevenly spaced, arching gently (not the brow's own peak) and
    waving a little, each breaking up along its length (its depth waxing and waning)."""
    names = brow_points(side)
    pts = np.array([head.point(n) for n in names])
    inner, outer = pts[0], pts[2]
    ax = sgn * gx
    t = np.clip((ax - abs(inner[0])) / (abs(outer[0]) - abs(inner[0])), -0.5, 1.5)
    base = inner[1] + t * (outer[1] - inner[1]) + 0.25 * (pts[1, 1] - (inner[1] + outer[1]) / 2) * (1 - (2 * t - 1) ** 2)
    out = np.zeros_like(gx)
    for k, (offset, depth, phase) in enumerate(FOREHEAD_LINES):
        wave = 0.0005 * np.sin(2 * np.pi * ax / 0.034 + phase)
        along = 0.5 + 0.5 * np.sin(2 * np.pi * ax / (0.019 + 0.004 * k) + 2.1 * phase) ** 2
        out += depth * along * _line(gy - base - offset - 0.002 * (ax / 0.04) ** 2 - wave, 0.0014)
    reach = smoothstep(ax, 0.003, 0.012) * (1.0 - smoothstep(ax, abs(outer[0]) - 0.005, abs(outer[0]) + 0.01))
    return out * reach


#: The forehead's lines: (height above the brow line (m), depth, phase of its waves), by eye.
FOREHEAD_LINES = ((0.0095, 1.0, 0.4), (0.0155, 0.8, 2.3), (0.0255, 0.62, 4.1), (0.0320, 0.42, 1.2))


def _furrow(head: Head, gx, gy) -> np.ndarray:
    inner = brow_points("left")[0], brow_points("right")[0]
    y0 = (head.point(inner[0])[1] + head.point(inner[1])[1]) / 2
    height = smoothstep(gy, y0 - 0.006, y0 - 0.002) * (1.0 - smoothstep(gy, y0 + 0.008, y0 + 0.016))
    lines = _line(np.abs(gx) - 0.0045) + 0.5 * _line(np.abs(gx) - 0.0095)
    return lines * height


def _nasolabial(head: Head, gx, gy, side: str, sgn: float) -> np.ndarray:
    """From just beside the nose's wing to beside the lip's corner, bowing out towards the cheek,
    deepest by the wing and gone by the corner's height."""
    wing, corner = ("9.1", "8.3") if side == "left" else ("9.2", "8.4")
    a = head.point(wing) + [sgn * 0.003, 0.001, 0.0]
    b = head.point(corner) + [sgn * 0.0035, 0.001, 0.0]
    t = np.clip(((gx - a[0]) * (b[0] - a[0]) + (gy - a[1]) * (b[1] - a[1])) /
                ((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2), 0.0, 1.0)
    bow = sgn * 0.003 * np.sin(np.pi * t)  # the fold bows out towards the cheek
    d = np.hypot(gx - (a[0] + t * (b[0] - a[0]) + bow), gy - (a[1] + t * (b[1] - a[1])))
    return _line(d, 0.0013) * (1.0 - 0.5 * t) * smoothstep(t, 0.0, 0.08) * (1.0 - smoothstep(t, 0.7, 1.0))


def _nose(head: Head, gx, gy) -> np.ndarray:
    """Short oblique lines on the upper sides of the nose (AU9's), running down and out from beside
    the bridge at about 30 degrees, each fading at both ends; nothing across the bridge itself."""
    top = (head.point("3.11")[1] + head.point("3.8")[1]) / 2 if "3.11" in head.points else head.point("9.3")[1] + 0.03
    out = np.zeros_like(gx)
    ax = np.abs(gx)
    for k in range(2):
        x0, y0 = 0.003 + 0.0008 * k, top - 0.002 - 0.0035 * k  # where the line starts, by the bridge
        u = (ax - x0) * 0.85 - (gy - y0) * 0.53  # along the line, down and out
        v = (ax - x0) * 0.53 + (gy - y0) * 0.85  # across it
        span = smoothstep(u, 0.0, 0.0015) * (1.0 - smoothstep(u, 0.004, 0.007))
        out += (0.6 - 0.15 * k) * _line(v, 0.0015) * span
    return out * smoothstep(ax, 0.0022, 0.0032)
