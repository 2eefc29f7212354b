"""A lip's middle FAP given without the two FAPs beside it: the points beside it follow.

Why: MPEG-4 moves each feature point by its own FAP, so a profile that sets only raise_b_midlip
(FAP 5, the paper's fear) and leaves raise_b_lip_lm/rm (10, 11) at 0 asks the middle of the lower
lip to drop while the points 10 mm either side stay: on this head's coarse lip (one vertex between
2.3 and 2.8) that is a sharp V, which no face makes: the muscles that lower (or raise) a lip move all
of it. So where a lip's middle FAP is given and both its neighbours are 0, the neighbours are drawn
at ``share`` times the middle's value, the share by which MakeHuman's sculpted lip shapes (CC0,
``meshes/README.md``) move those points with the middle, measured on this head in FAP units:

* lower inner lip (5 -> 10, 11): ``mouth-depression-retraction`` moves 2.3 by -466 and 2.8/2.9 by
  -422 (0.91);
* upper inner lip (4 -> 8, 9): ``mouth-elevation`` moves 2.2 by -286 and 2.6/2.7 by -296 (1.03);
* lower outer lip (52 -> 57, 58): ``mouth-depression-retraction`` 8.2 -408, 8.7/8.8 -325 (0.80);
* upper outer lip (51 -> 55, 56): ``mouth-elevation`` 8.1 -180, 8.5/8.6 -209 (1.16).

The other way round too: a middle FAP not given while both its neighbours are, alike in sign, is
drawn at their mean over the share (anger's AU23 raises 2.6 and 2.7 by 4 mm and leaves 2.2, which
made the upper lip an M). A FAP given (even one of the two neighbours) is never filled: then the
profile says what it wants. The filled FAPs are reported, asked 0 (:mod:`fapreview.face.drawn`).
"""

from __future__ import annotations

from collections.abc import Mapping

from ..core.faps import FAPS
from ..core.profile import round_half_away

#: (middle FAP, its two neighbours, the share they follow with) per lip contour.
FILLS: tuple[tuple[int, tuple[int, int], float], ...] = (
    (5, (10, 11), 0.91),
    (4, (8, 9), 1.03),
    (52, (57, 58), 0.80),
    (51, (55, 56), 1.16),
)


def fill_neighbours(values: Mapping[int, int]) -> tuple[dict[int, int], dict[int, str]]:
    """The values with each lone middle FAP's neighbours filled (and each lone pair's middle), and
    per filled FAP why."""
    out = dict(values)
    notes: dict[int, str] = {}
    for middle, pair, share in FILLS:
        value = values.get(middle, 0)
        sides = [values.get(f, 0) for f in pair]
        if value and not any(sides):
            for f in pair:
                out[f] = int(round_half_away(share * value))
                notes[f] = (f"filled from FAP {middle} ({FAPS[middle].name}) = {value}: a lip's middle alone "
                            f"would make a V, so its neighbours follow it ({share:g} of it, as MakeHuman's "
                            "sculpted lip shapes move them)")
        elif not value and all(sides) and (sides[0] > 0) == (sides[1] > 0):
            mean = (sides[0] + sides[1]) / 2
            out[middle] = int(round_half_away(mean / share))
            notes[middle] = (f"filled from FAPs {pair[0]} and {pair[1]} ({sides[0]}, {sides[1]}): a lip's sides "
                             f"alone would make it an M, so its middle follows them (1/{share:g} of them, as "
                             "MakeHuman's sculpted lip shapes move it)")
    return out, notes
