"""FAP values judged against the FAP table alone, before any head sees them, and the one bound
that every FAP value and range in fapreview keeps.

MPEG-4 sets no normative limits on a FAP's value, yet a value far outside what a face can make
would only mislead an expert, so every consumer applies the same two thresholds: "plausible" is
Greta's editor range (the FAP table's practical range) times :data:`PLAUSIBLE_FACTOR`, or for
rotations up to 90 degrees; "absurd" is :data:`ABSURD_FACTOR` times that range, or a rotation past
:data:`ABSURD_ANGLE` (half a turn), which no face can make. The absurd threshold is the bound
(:data:`BOUNDS`): a profile's range, a sample, a `.fap` value read or written, a correction all
stay within +-BOUNDS[fap] (8640 for open_jaw, 314159 for a rotation); FAPs with no practical range
(the pupils) are bounded by :data:`ABSURD_FACTOR` whole FAPU0 (8 x 1024). Only the table is
needed, so the check lives in the core and needs no head.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Mapping
from types import MappingProxyType
from typing import Any

from .errors import FapValueError, brief
from .faps import ANGLE_UNIT, FAPS, FAPU_STEPS, LOW_LEVEL, Fap

FapValues = Mapping[int, int] | Iterable[tuple[int, int]]

#: Largest angle (radians) a rotation FAP may ask for before it is an error, not a warning.
ABSURD_ANGLE = math.pi
#: A linear FAP beyond this many times its practical range is an error.
ABSURD_FACTOR = 8.0
#: ... and beyond this many times, a warning.
PLAUSIBLE_FACTOR = 1.5


def _practical_limit(info: Fap) -> int | None:
    return max(abs(x) for x in info.practical_range) if info.practical_range else None


def _bound(info: Fap) -> int:
    if info.is_rotation:
        return int(ABSURD_ANGLE / ANGLE_UNIT)
    limit = _practical_limit(info)
    return int(ABSURD_FACTOR * (limit if limit is not None else FAPU_STEPS))


#: FAP (3-68) -> the largest |value| it may take anywhere in fapreview.
BOUNDS: Mapping[int, int] = MappingProxyType({f: _bound(FAPS[f]) for f in LOW_LEVEL})


def beyond_bound(fap: int, value: float) -> str | None:
    """Why ``value`` is beyond FAP ``fap``'s bound (:data:`BOUNDS`), or None when it is within."""
    bound = BOUNDS[fap]
    if -bound <= value <= bound:
        return None
    info = FAPS[fap]
    tail = f": beyond fapreview's bound for it, +-{bound}"
    if info.is_rotation:
        degrees = f" ({math.degrees(abs(value) * ANGLE_UNIT):.0f} degrees)" if abs(value) < 10**12 else ""
        return (f"FAP {fap} ({info.name}) = {value} is a rotation of more than half a turn"
                f"{degrees}, not a face{tail}")
    if info.practical_range:
        lo, hi = info.practical_range
        return (f"FAP {fap} ({info.name}) = {value} is more than {ABSURD_FACTOR:g} times its "
                f"practical range ({lo}..{hi}){tail}")
    return (f"FAP {fap} ({info.name}) = {value} is more than {ABSURD_FACTOR:g} whole FAPU0 "
            f"({ABSURD_FACTOR:g} x {FAPU_STEPS}){tail}")


def whole(value: Any, what: str, error: type[Exception] = FapValueError) -> int:
    """``value`` as a whole number of FAP units (an integral float too), or ``error`` saying why
    not; ``what`` names the value in the message. Strings are never numbers here."""
    if isinstance(value, bool):
        raise error(f"{what} is {value!r}, not an integer")
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        try:
            real = float(value)
        except OverflowError:
            real = math.inf
        if not math.isfinite(real):
            raise error(f"{what} is {brief(value)}, not a finite integer")
        if real.is_integer():
            return int(real)
        raise error(f"{what} is {brief(value)}, not an integer (FAP values are whole FAP units)")
    raise error(f"{what} is {brief(value)}, not an integer")


def fap_value(fap: int, value: Any, what: str, error: type[Exception] = FapValueError) -> int:
    """A value of low-level FAP ``fap``: a whole number within its bound (:data:`BOUNDS`)."""
    number = whole(value, what, error)
    problem = beyond_bound(fap, number)
    if problem:
        raise error(problem)
    return number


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
    """Warnings for implausible values; raises :class:`FapValueError` for values beyond the bound,
    so that a broken profile fails before it is drawn as a broken face."""
    out = []
    for fap, value in as_dict(values).items():
        info = FAPS[fap]
        if info.high_level or value == 0:
            continue
        problem = beyond_bound(fap, value)
        if problem:
            raise FapValueError(problem)
        if info.unidirectional and value < 0 and fap in (3, 14):
            out.append(f"FAP {fap} ({info.name}) is unidirectional; {value} < 0 moves it the other way")
        problem = _rotation_problem(info, value) if info.is_rotation else _linear_problem(info, value)
        if problem:
            out.append(problem)
    return out


def range_warnings(faps: Mapping[int, tuple[int, int]]) -> list[str]:
    """The warnings of :func:`check_values` for ranges, once per FAP, for the end farther from 0
    (a range that reaches far outside its FAP's practical range is legal, but the face will look
    broken)."""
    out = []
    for fap, (lo, hi) in faps.items():
        out += check_values({fap: lo if abs(lo) > abs(hi) else hi})
    return out


def _rotation_problem(info: Fap, value: int) -> str | None:
    angle = abs(value) * ANGLE_UNIT
    limit = _practical_limit(info) or 0
    if angle > max(limit * ANGLE_UNIT, math.pi / 2):
        return (f"FAP {info.num} ({info.name}) = {value}: {math.degrees(angle):.0f} degrees is "
                "beyond any plausible range")
    return None


def _linear_problem(info: Fap, value: int) -> str | None:
    limit = _practical_limit(info)
    if limit is None or abs(value) <= PLAUSIBLE_FACTOR * limit:
        return None
    lo, hi = info.practical_range or (0, 0)
    return (f"FAP {info.num} ({info.name}) = {value} is far outside its practical range "
            f"({lo}..{hi}); the face will look broken")
