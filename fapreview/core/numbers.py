"""What counts as a number wherever fapreview reads one: a real number that is an ``int`` or a
``float`` (never a bool, never text), finite, and where a bound applies, within it. Every checker
of the core (options, activations and evaluations, timings, seeds, stored rows, traces, ids)
asks these, and keeps its own words for what the number is and what it may be.
"""

from __future__ import annotations

import math

from .errors import brief


def finite_real(value: object) -> int | float | None:
    """``value`` itself when it is a finite number (an int stays an int), or None when it is
    not one: a bool, text, None, NaN, an infinity, or an integer too large for a float."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        finite = math.isfinite(value)
    except OverflowError:  # an integer of hundreds of digits
        return None
    return value if finite else None


def whole_number(value: object) -> int | None:
    """``value`` as a whole number (an ``int``, not a bool, not a float), or None."""
    return value if isinstance(value, int) and not isinstance(value, bool) else None


def real_in(value: object, lo: float, hi: float, *, lo_open: bool = False) -> bool:
    """Whether ``value`` is a finite number in [lo, hi] (in (lo, hi] with ``lo_open``)."""
    real = finite_real(value)
    return real is not None and (lo < real if lo_open else lo <= real) and real <= hi


def whole_in(value: object, lo: int, hi: int) -> bool:
    """Whether ``value`` is a whole number in [lo, hi]."""
    number = whole_number(value)
    return number is not None and lo <= number <= hi


def not_a_number(value: object, what: str) -> str | None:
    """Why ``value`` is no finite number, as one line (``what`` names it), or None when it is one."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return f"{what} is {brief(value)}, not a number"
    if finite_real(value) is None:
        return f"{what} is {brief(value)}, not a finite number"
    return None


def real_number(value: object, what: str, error: type[Exception]) -> int | float:
    """``value`` when it is a finite number, else ``error`` saying why not (:func:`not_a_number`)."""
    real = finite_real(value)
    if real is None:
        raise error(not_a_number(value, what))
    return real
