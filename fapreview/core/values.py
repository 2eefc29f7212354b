"""FAP values judged against the FAP table alone, before any head sees them.

MPEG-4 sets no normative limits on a FAP's value, yet a value far outside what a face can make
would only mislead an expert, so every consumer (the renderer, the command line) applies the same
two thresholds: "plausible" is Greta's editor range (the FAP table's practical range) times
:data:`PLAUSIBLE_FACTOR`, or for rotations up to 90 degrees; "absurd" is :data:`ABSURD_FACTOR`
times that range, or a rotation past :data:`ABSURD_ANGLE`, which no face can make. Only the
table is needed, so the check lives in the core and needs no head.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

from .errors import FapValueError
from .faps import ANGLE_UNIT, FAPS, Fap

FapValues = Mapping[int, int] | Iterable[tuple[int, int]]

#: Largest angle (radians) a rotation FAP may ask for before it is an error, not a warning.
ABSURD_ANGLE = math.pi
#: A linear FAP beyond this many times its practical range is an error.
ABSURD_FACTOR = 8.0
#: ... and beyond this many times, a warning.
PLAUSIBLE_FACTOR = 1.5


def as_dict(values: FapValues) -> dict[int, int]:
    """FAP values as ``{fap: int}`` from a mapping or (fap, value) pairs; callers accept both
    because profiles hand out mappings and render requests hold sorted pairs."""
    items = values.items() if isinstance(values, Mapping) else values
    out: dict[int, int] = {}
    for fap, value in items:
        fap = int(fap)
        if fap not in FAPS:
            raise FapValueError(f"FAP {fap} does not exist: FAPs are numbered 1-68")
        out[fap] = int(value)
    return out


def check_values(values: FapValues) -> list[str]:
    """Warnings for implausible values; raises :class:`FapValueError` for absurd ones, so that a
    broken profile fails before it is drawn as a broken face."""
    out = []
    for fap, value in as_dict(values).items():
        info = FAPS[fap]
        if info.high_level or value == 0:
            continue
        if info.unidirectional and value < 0 and fap in (3, 14):
            out.append(f"FAP {fap} ({info.name}) is unidirectional; {value} < 0 moves it the other way")
        problem = _rotation_problem(fap, info, value) if info.is_rotation else _linear_problem(fap, info, value)
        if problem:
            out.append(problem)
    return out


def _rotation_problem(fap: int, info: Fap, value: int) -> str | None:
    angle = abs(value) * ANGLE_UNIT
    if angle > ABSURD_ANGLE:
        raise FapValueError(f"FAP {fap} ({info.name}) = {value} is a rotation of "
                            f"{math.degrees(angle):.0f} degrees: not a face")
    limit = max(abs(x) for x in info.practical_range) if info.practical_range else 0
    if angle > max(limit * ANGLE_UNIT, math.pi / 2):
        return (f"FAP {fap} ({info.name}) = {value}: {math.degrees(angle):.0f} degrees is "
                "beyond any plausible range")
    return None


def _linear_problem(fap: int, info: Fap, value: int) -> str | None:
    if not info.practical_range:
        return None
    limit = max(abs(x) for x in info.practical_range)
    lo, hi = info.practical_range[0], info.practical_range[1]
    if abs(value) > ABSURD_FACTOR * limit:
        raise FapValueError(f"FAP {fap} ({info.name}) = {value} is more than {ABSURD_FACTOR:g} times "
                            f"its practical range ({lo}..{hi})")
    if abs(value) > PLAUSIBLE_FACTOR * limit:
        return (f"FAP {fap} ({info.name}) = {value} is far outside its practical range "
                f"({lo}..{hi}); the face will look broken")
    return None
