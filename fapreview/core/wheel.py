"""The activation-evaluation plane: wheel angles, arcs between archetypes, and where a point falls.

The paper writes omega = tan^-1(a/e), which cannot tell opposite quadrants apart; fapreview takes
``atan2`` as the default and keeps ``atan`` for reproduction only (docs/method.md 1). Arcs between
two archetypes are the shorter way round the wheel, crossing 0/360 degrees when that is shorter.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Literal

from .errors import RuleError, brief
from .numbers import not_a_number, real_in, whole_number

AngleForm = Literal["atan2", "atan"]
#: Whissell's scale runs from about -3 to +3; a lexicon entry or a point may go to 3.5 either way.
SCALE_LIMIT = 3.5
#: Two angles this close (degrees) are one: a point on an archetype's own angle.
SAME_ANGLE = 1e-9


def scale_problem(value: object, what: str) -> str | None:
    """Why ``value`` cannot be an activation or an evaluation (``what`` names it), or None."""
    problem = None if whole_number(value) is not None else not_a_number(value, what)
    if problem is not None:  # (an integer, however large, is a number: outside the scale)
        return problem
    if not real_in(value, -SCALE_LIMIT, SCALE_LIMIT):
        shown = f"{value:g}" if isinstance(value, float) else brief(value)
        return (f"{what} is {shown}, outside Whissell's scale (about -3 to +3; fapreview takes "
                f"-{SCALE_LIMIT:g} to {SCALE_LIMIT:g})")
    return None


def same_angle(omega1: float, omega2: float) -> bool:
    """Whether two wheel angles (degrees) are one, across 0/360 too."""
    return abs((omega1 - omega2 + 180.0) % 360.0 - 180.0) < SAME_ANGLE


def angle(activation: float, evaluation: float, form: AngleForm = "atan2") -> float:
    """The wheel angle in degrees: in [0, 360) for ``atan2``, in (-90, 90] for the literal ``atan``."""
    if not (math.isfinite(activation) and math.isfinite(evaluation)):
        raise RuleError(f"the point ({activation}, {evaluation}) is not finite")
    if form == "atan2":
        if activation == 0 and evaluation == 0:
            raise RuleError("the origin (0, 0) has no angle on the wheel")
        return math.degrees(math.atan2(activation, evaluation)) % 360.0
    if form == "atan":
        if evaluation == 0:
            raise RuleError(
                f"the literal angle tan^-1(a/e) divides by zero at evaluation 0 (a = {activation}); "
                "use the atan2 angle"
            ).answered_by("angle=atan2")
        return math.degrees(math.atan(activation / evaluation))
    raise RuleError(f"unknown angle form {form!r} (atan2 or atan)")


def strength(activation: float, evaluation: float) -> float:
    """Emotional strength: the distance from the origin (the paper, section 2)."""
    return math.hypot(activation, evaluation)


@dataclass(frozen=True)
class Arc:
    """The arc from ``start`` to ``start + span`` degrees; ``span`` is signed (negative: clockwise)."""

    start: float
    span: float

    def position(self, omega: float, form: AngleForm = "atan2") -> float:
        """t along the arc: 0 at its start, 1 at its end; outside [0, 1] when omega is off the arc."""
        if self.span == 0:
            raise RuleError("the two archetypes sit at the same angle; the arc between them is empty")
        if form == "atan":
            return (omega - self.start) / self.span
        size = abs(self.span)
        # Distance travelled from the start in the arc's own direction, in [0, 360).
        d = ((omega - self.start) if self.span > 0 else (self.start - omega)) % 360.0
        if d <= size:
            return d / size
        # Off the arc: report the nearer overshoot, so that clamping snaps to the nearer end.
        beyond_end, before_start = d - size, 360.0 - d
        return 1.0 + beyond_end / size if beyond_end <= before_start else -before_start / size


def arc_between(omega1: float, omega2: float, form: AngleForm = "atan2") -> Arc:
    """The arc from archetype 1 to archetype 2: the shorter way round for ``atan2``; for the literal
    ``atan`` the plain interval, as the paper's omega_A1 < omega_I < omega_A2 reads."""
    if form == "atan":
        return Arc(omega1, omega2 - omega1)
    span = (omega2 - omega1) % 360.0
    if span > 180.0:
        span -= 360.0
    if abs(abs(span) - 180.0) < 1e-9:
        raise RuleError(
            "the two archetypes are opposite on the wheel: no arc between them is the shorter one"
        )
    return Arc(omega1, span)


def adjacent_pair(
    omega: float, anchors: Iterable[tuple[str, float]]
) -> tuple[str, str]:
    """The two archetypes next to ``omega`` going round the wheel (wrapping at 0/360), ordered
    counter-clockwise: the first is the one just below omega."""
    ordered: Sequence[tuple[str, float]] = sorted(anchors, key=lambda a: a[1] % 360.0)
    if len(ordered) < 2:
        raise RuleError("at least two archetypes with wheel positions are needed to pick a pair")
    omega %= 360.0
    below = [a for a in ordered if a[1] % 360.0 <= omega]
    lower = below[-1] if below else ordered[-1]
    above = [a for a in ordered if a[1] % 360.0 > omega]
    upper = above[0] if above else ordered[0]
    return lower[0], upper[0]
