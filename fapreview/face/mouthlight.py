"""How much light reaches the teeth through the lips' opening, per pose: teeth behind a slit are in
shadow.

Why: the renderer casts no shadows, so teeth behind lips that part by a millimetre were lit as if
the mouth were open, and showed as white slivers along the lips (sadness presses the lips but
parts them a little at the corners). Here each tooth vertex is as bright as the opening in front of
it is high: dark behind a slit under ``DARK`` and fully lit from ``LIT``, the opening taken as the
largest within ``SPREAD`` either side of the vertex (a tooth is seen a little aslant, and the far
side's teeth in the three-quarter view through the middle of the mouth). The thresholds are
fapreview's choice by eye. No OpenGL here.
"""

from __future__ import annotations

import numpy as np

from .falloff import smoothstep
from .mesh import Head
from .regions import contact_arc

DARK, LIT, SPREAD = 0.001, 0.004, 0.002
#: Teeth behind closed lips keep this much light (the cavity's own dim light).
FLOOR = 0.12


def opening(head: Head, skin: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The height (metres) of the lips' opening at each neutral x: the upper inner contour's
    height less the lower one's, in the pose (0 where they touch, and beyond the corners)."""
    upper = contact_arc(head, "lip_contact", +1.0)
    lower = contact_arc(head, "lip_contact", -1.0)
    if upper is None or lower is None:
        return np.full(len(x), LIT)
    v = head.vertices
    grid = np.linspace(v[upper, 0].min(), v[upper, 0].max(), 121)
    gap = np.interp(grid, v[upper, 0], skin[upper, 1]) - np.interp(grid, v[lower, 0], skin[lower, 1])
    gap = np.maximum(gap, 0.0)
    step = grid[1] - grid[0]
    reach = max(1, int(round(SPREAD / step)))
    widened = np.array([gap[max(0, i - reach):i + reach + 1].max() for i in range(len(grid))])
    return np.interp(x, grid, widened, left=widened[0], right=widened[-1])


def teeth_light(head: Head, skin: np.ndarray, x: np.ndarray) -> np.ndarray:
    """(k,) brightness in [FLOOR, 1] of tooth (or gum) vertices at neutral x under a posed skin."""
    return FLOOR + (1.0 - FLOOR) * smoothstep(opening(head, skin, x), DARK, LIT)
