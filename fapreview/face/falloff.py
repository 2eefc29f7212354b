"""The two smooth curves every zone, mask and guard of the face is made of.

Kept in one place because the face's promise that each feature point moves exactly by its FAP
rests on their end values: the raised cosine is exactly 1 at its centre, the smoothstep exactly 0
and 1 outside its edges, so a mask never leaks a little motion where it should give none.
"""

from __future__ import annotations

import numpy as np


def smoothstep(x: np.ndarray, a: float | np.ndarray, b: float | np.ndarray) -> np.ndarray:
    """0 below ``a``, 1 above ``b``, a cubic with flat ends between (no crease in the skin)."""
    t = np.clip((x - a) / (b - a), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def raised_cosine(t: np.ndarray) -> np.ndarray:
    """Xface's fall-off, halved so the feature point gets exactly 1: 0.5 (1 + cos(pi t)), 0 past 1."""
    return np.where(t < 1.0, 0.5 * (1.0 + np.cos(np.pi * np.minimum(t, 1.0))), 0.0)
