"""Where the wheel's labels go, so that no two overlap and none covers another word's dot.

Whissell's words crowd in places (anger and fear, disgust, suspicious and worried lie a few pixels
apart at the form's size), and labels drawn at a fixed offset from their dots overlapped there.
Each label is tried at positions around its dot, nearest first, then farther out (where the
wheel draws a line from the dot to it); the first free one is taken. Labels are placed in the
order given, so the caller puts the important ones (the archetypes, the chosen word) first.
Qt-free, so the rule is tested with any points and sizes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple


class Box(NamedTuple):
    """A rectangle: left, top, width, height (pixels)."""

    x: float
    y: float
    w: float
    h: float

    def overlaps(self, other: Box) -> bool:
        return (self.x < other.x + other.w and other.x < self.x + self.w
                and self.y < other.y + other.h and other.y < self.y + self.h)

    def inside(self, bounds: Box) -> bool:
        return (bounds.x <= self.x and self.x + self.w <= bounds.x + bounds.w
                and bounds.y <= self.y and self.y + self.h <= bounds.y + bounds.h)


#: Directions tried around a dot, as (horizontal, vertical) in -1, 0, 1: right first (the way a
#: reader's eye goes), then below, above, left...
DIRECTIONS = ((1, 0), (1, 1), (1, -1), (0, 1), (0, -1), (-1, 0), (-1, 1), (-1, -1))
#: How far out positions are tried, in steps of the label's height beyond the nearest ring.
RINGS = 8


def dot_box(x: float, y: float, radius: float) -> Box:
    return Box(x - radius, y - radius, 2 * radius, 2 * radius)


def candidates(x: float, y: float, w: float, h: float, radius: float,
               gap: float) -> list[tuple[Box, bool]]:
    """Positions for a label of ``w`` x ``h`` beside a dot at (x, y), nearest first, each with
    whether it is far enough to need a line back to its dot."""
    out = []
    for ring in range(RINGS + 1):
        d = radius + gap + ring * h
        for dx, dy in DIRECTIONS:
            if dx:  # beside the dot: level with it, just below or just above its centre
                left = x + d if dx > 0 else x - d - w
                top = y - h / 2 + dy * (h / 2 + ring * h)
            else:  # centred under or over it
                left, top = x - w / 2, (y + d if dy > 0 else y - d - h)
            out.append((Box(left, top, w, h), ring > 0))
    return out


def place_labels(sizes: Sequence[tuple[float, float]], dots: Sequence[tuple[float, float, float]],
                 bounds: Box, gap: float = 3.0) -> list[tuple[Box, bool] | None]:
    """For each label (its size, beside the dot of the same index), a free position and whether
    it needs a line to its dot; None when no free position was found (the wheel then draws it
    where it overlaps least: never the case at the form's sizes, which the tests check)."""
    taken: list[Box] = []
    dot_boxes = [dot_box(*d) for d in dots]
    placed: list[tuple[Box, bool] | None] = []
    for i, ((w, h), (x, y, r)) in enumerate(zip(sizes, dots, strict=True)):
        found = None
        for box, far in candidates(x, y, w, h, r, gap):
            if box.inside(bounds) and not any(box.overlaps(t) for t in taken) \
                    and not any(box.overlaps(d) for j, d in enumerate(dot_boxes) if j != i):
                found = (box, far)
                break
        if found is not None:
            taken.append(found[0])
        placed.append(found)
    return placed
