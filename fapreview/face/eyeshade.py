"""The shadow the lids cast on the eyeball, per pose: without it the ball reads as a flat grey disc
in a hole (fear's wide-open lids showed a "grey ring of sclera").

The renderer casts no shadows, so the shading is painted onto the eyeball's vertices in every pose
(they are uploaded every frame anyway): darker just under the upper lid's margin (the lid and its
lashes shade the ball there; at most ``UPPER_SHADOW``, fading over ``UPPER_REACH``) and a little
just above the lower lid's, where they are in the pose, so the shadow follows a raised or a
lowered lid. Strengths and reaches are fapreview's choice by eye. No OpenGL here.
"""

from __future__ import annotations

import numpy as np

from .falloff import smoothstep
from .mesh import Head
from .regions import contact_arc

UPPER_SHADOW, UPPER_REACH = 0.42, 0.0035
LOWER_SHADOW, LOWER_REACH = 0.18, 0.0015


def lid_shadow(head: Head, skin: np.ndarray, side: str, eye: np.ndarray) -> np.ndarray:
    """(k,) brightness factor in [0, 1] of each vertex of one posed eyeball (``eye``), from the
    posed skin's lid margins; 1 for a head without lid-margin arcs."""
    out = np.ones(len(eye))
    upper = contact_arc(head, f"lid_margin_{side}", +1.0)
    lower = contact_arc(head, f"lid_margin_{side}", -1.0)
    if upper is None or lower is None:
        return out
    x, y = eye[:, 0], eye[:, 1]
    for arc, strength, reach, sign in ((upper, UPPER_SHADOW, UPPER_REACH, 1.0),
                                       (lower, LOWER_SHADOW, LOWER_REACH, -1.0)):
        p = skin[arc]
        order = np.argsort(p[:, 0])
        margin = np.interp(x, p[order, 0], p[order, 1])
        inside = sign * (margin - y)  # how far inside the opening, from this lid
        out *= 1.0 - strength * (1.0 - smoothstep(inside, 0.0, reach))
    return out
