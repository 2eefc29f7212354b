"""Displacement heat maps: skin coloured by how far each vertex moved from the neutral face, or
(a difference map) from where another set of FAP values put it.

Kept apart from the renderer (no OpenGL here) because the colours are plain data: the app may
want the same scale for a legend.
"""

from __future__ import annotations

import numpy as np

#: Colour stops from "did not move" to "moved the most": grey-blue, teal, yellow, red.
STOPS = np.array([[0.62, 0.64, 0.70], [0.10, 0.55, 0.62], [0.95, 0.85, 0.20], [0.85, 0.12, 0.10]])


def heat_colors(displacement: np.ndarray, vmax_mm: float | None = None) -> tuple[np.ndarray, float]:
    """RGBA uint8 per vertex for displacements in metres, and the scale's top in millimetres
    (the largest displacement unless ``vmax_mm`` fixes it, so that two maps can be compared)."""
    mm = np.asarray(displacement, float) * 1000.0
    top = float(vmax_mm) if vmax_mm else max(float(mm.max()), 0.5)
    t = np.clip(mm / top, 0.0, 1.0) * (len(STOPS) - 1)
    i = np.minimum(t.astype(int), len(STOPS) - 2)
    f = (t - i)[:, None]
    rgb = STOPS[i] * (1 - f) + STOPS[i + 1] * f
    rgba = np.c_[np.round(rgb * 255), np.full(len(mm), 255)].astype(np.uint8)
    return rgba, top


def difference(skin: np.ndarray, base_skin: np.ndarray) -> np.ndarray:
    """(n,) metres between two poses of one head's skin, (n, 3) each: what a difference map
    colours, so that it is the "did not move" colour wherever the two sets of values agree."""
    return np.linalg.norm(np.asarray(skin, float) - np.asarray(base_skin, float), axis=1)


def add_scale_bar(image: np.ndarray, vmax_mm: float) -> np.ndarray:
    """The image with a colour bar and its range ("0 - 6.2 mm") drawn along the bottom."""
    from PIL import Image, ImageDraw

    h, w = image.shape[:2]
    im = Image.fromarray(image)
    draw = ImageDraw.Draw(im)
    bar_w, bar_h = int(w * 0.5), max(4, h // 40)
    x0, y0 = (w - bar_w) // 2, h - bar_h - max(14, h // 18)
    for k in range(bar_w):
        c, _ = heat_colors(np.array([k / (bar_w - 1) * vmax_mm / 1000.0]), vmax_mm)
        draw.line([(x0 + k, y0), (x0 + k, y0 + bar_h)], fill=tuple(int(v) for v in c[0, :3]))
    draw.text((x0, y0 + bar_h + 2), "0", fill=(20, 20, 20))
    label = f"{vmax_mm:.1f} mm"
    draw.text((x0 + bar_w - 6 * len(label), y0 + bar_h + 2), label, fill=(20, 20, 20))
    return np.asarray(im)
