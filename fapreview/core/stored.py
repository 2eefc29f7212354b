"""Trusted reads of what fapreview stored earlier: the shape of the data checked, today's input
bounds not.

The core refuses a request, a profile or a FAP value beyond today's bounds (a length factor of
20, a point beyond +-3.5, a range past the FAP's bound) at the door, so none can be made again.
But a review store keeps what an older fapreview accepted, and the experts' verdicts on it are
worth as much as any: such a row must stay readable, shown with a note that it is outside today's
bounds, and never block the rest of the review. These readers first try the core's own checks;
only when those refuse do they check the shape alone (the right types, finite numbers, lo <= hi),
build the object without today's bounds, and return today's refusal as a note. Data of the wrong
shape is still refused: it cannot be read at all.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, TypeVar

from .errors import FapreviewError, brief
from .generate import ACTIVATIONS, ANGLES, WEIGHTS, Options, Request
from .jsonio import request_from_dict, values_from_dict
from .numbers import real_number, whole_number
from .profile import Profile, check_range, fap_key
from .ruleset import RuleSet, from_request_dict
from .values import beyond_bound, whole

T = TypeVar("T")

#: What a note on stored data says before today's refusal.
OUTSIDE = "outside today's bounds (stored by an earlier fapreview)"
#: How the core's profile messages start (the note names the profile its own way).
_PROFILE = re.compile(r"^profile (?:'[^']*'|\"[^\"]*\")(?:: |, )")


class StoredShapeError(FapreviewError, ValueError):
    """Stored data of the wrong shape: not what any fapreview wrote, so it cannot be read."""


def _built(cls: type[T], **fields: Any) -> T:
    """An instance of a frozen dataclass with ``fields``, without its ``__post_init__`` checks
    (which hold today's bounds); the caller checked the shape."""
    obj: T = object.__new__(cls)
    for name, value in fields.items():
        object.__setattr__(obj, name, value)
    return obj


def _real(value: Any, what: str) -> float:
    return real_number(value, what, StoredShapeError)


def _integer(value: Any, what: str) -> int:
    number = whole_number(value)
    if number is None:
        raise StoredShapeError(f"{what} is {brief(value)}, not a whole number")
    return number


def _choice(value: Any, choices: tuple[str, ...], what: str) -> str:
    if value not in choices:
        raise StoredShapeError(f"{what} is {brief(value)}, not one of {', '.join(choices)}")
    return str(value)


def _options(raw: Any) -> Options:
    """Options of the right shape, whatever their bounds."""
    if not isinstance(raw, Mapping):
        raise StoredShapeError(f"the options are {brief(raw)}, not an object")
    unknown = sorted(set(raw) - set(Options.__dataclass_fields__))
    if unknown:
        raise StoredShapeError(f"the options hold {brief(unknown[0])}, which no fapreview wrote")
    base = Options().as_dict()
    given = {**base, **raw}
    clamp = given["clamp"]
    if not isinstance(clamp, bool):
        raise StoredShapeError(f"clamp is {brief(clamp)}, not true or false")
    return _built(
        Options, weights=_choice(given["weights"], WEIGHTS, "weights"),
        activation=_choice(given["activation"], ACTIVATIONS, "activation"),
        angle=_choice(given["angle"], ANGLES, "angle"),
        length_factor=_real(given["length_factor"], "the length factor"), clamp=clamp,
        samples=_integer(given["samples"], "samples"), seed=_integer(given["seed"], "the seed"),
        sigma_divisor=_real(given["sigma_divisor"], "the sigma divisor"),
        rules=_rules(given.get("rules")))


def _rules(raw: Any) -> RuleSet | None:
    """A stored request's rule set (None: its options' own), which must read as recorded."""
    if raw is None:
        return None
    try:
        return from_request_dict(raw)
    except FapreviewError as err:
        raise StoredShapeError(str(err)) from None


def _request(raw: Mapping[str, Any]) -> Request:
    """A request of the right shape, whatever its bounds: a word (text) or a point (two finite
    numbers), an optional pair of two different names, options of the right shape."""
    term, a, e = raw.get("term"), raw.get("activation"), raw.get("evaluation")
    if (term is None) == (a is None and e is None):
        raise StoredShapeError("a request is either a word or a point (activation, evaluation)")
    if term is not None and not (isinstance(term, str) and term.strip()):
        raise StoredShapeError(f"the word is {brief(term)}, not a word")
    if term is None:
        a, e = _real(a, "activation"), _real(e, "evaluation")
    pair = raw.get("pair") or None
    if pair is not None:
        if not isinstance(pair, (list, tuple)) or len(pair) != 2 \
                or not all(isinstance(x, str) and x for x in pair) or pair[0] == pair[1]:
            raise StoredShapeError(f"a pair names two different emotions, got {brief(pair)}")
        pair = (pair[0], pair[1])
    return _built(Request, term=term, activation=a, evaluation=e, pair=pair,
                  options=_options(raw.get("options") or {}))


def read_request(raw: Any, origin: str) -> tuple[Request, tuple[str, ...]]:
    """A stored request and its notes: the core's request
    (:func:`~fapreview.core.jsonio.request_from_dict`) when it accepts it; else, when only today's
    bounds refuse it, the request as stored and that refusal as a note."""
    try:
        return request_from_dict(raw, origin), ()
    except FapreviewError as today:
        if not isinstance(raw, Mapping):
            raise
        try:
            request = _request(raw)
        except StoredShapeError as err:
            raise FapreviewError(f"{origin}: the request is malformed ({err})") from None
        return request, (f"{origin} is {OUTSIDE}: {_reason(today, origin)}",)


def _reason(err: FapreviewError, origin: str) -> str:
    """Today's refusal without the origin it starts with (the note names it already)."""
    text = str(err)
    for prefix in (f"{origin}: the request is not valid: ", f"{origin}: "):
        if text.startswith(prefix):
            return text[len(prefix):]
    return text


def read_profile(name: str, faps: Any, provenance: Any,
                 what: str = "the profile") -> tuple[Profile, tuple[str, ...]]:
    """A stored profile and its notes: the core's profile when it accepts the ranges; else, when
    only today's bounds refuse them (a range past the FAP's bound, below 0 for a unidirectional
    FAP), the ranges as stored, each refusal a note (``what`` names the profile there). Keys that are not FAPs 3-68, a range that is
    not two whole numbers lo <= hi, a provenance that is not an object: refused."""
    try:
        return Profile.create(name, faps, None, None, provenance), ()
    except FapreviewError:
        if not isinstance(faps, Mapping) or not (provenance is None
                                                  or isinstance(provenance, Mapping)):
            raise
    ranges: dict[int, tuple[int, int]] = {}
    notes = []
    for key, rng in faps.items():
        fap = fap_key(key, name)
        if not isinstance(rng, (list, tuple)) or len(rng) != 2:
            raise StoredShapeError(f"profile {brief(name)}, FAP {fap}: a range is two numbers "
                                   f"[lo, hi], got {brief(rng)}")
        lo, hi = (whole(x, f"profile {brief(name)}, FAP {fap}: a bound", StoredShapeError)
                  for x in rng)
        if lo > hi or fap in ranges:
            raise StoredShapeError(f"profile {brief(name)}, FAP {fap}: [{lo}, {hi}] is not a range")
        try:
            check_range(name, fap, (lo, hi))
        except FapreviewError as today:
            notes.append(f"{what} is {OUTSIDE}: {_PROFILE.sub('', str(today))}")
        ranges[fap] = (lo, hi)
    profile = _built(Profile, name=name, faps=MappingProxyType(dict(sorted(ranges.items()))),
                     archetype=None, index=None,
                     provenance=MappingProxyType(dict(provenance or {})))
    return profile, tuple(notes)


def read_values(raw: Any, what: str) -> tuple[Mapping[int, int], tuple[str, ...]]:
    """Stored FAP values (``{"3": v}``) and their notes: whole numbers keyed by FAPs 3-68, each
    value past its FAP's bound a note rather than a refusal. ``what`` names them (a sample)."""
    try:
        return values_from_dict(raw), ()
    except FapreviewError:
        if not isinstance(raw, Mapping):
            raise
    values: dict[int, int] = {}
    notes = []
    for key, value in raw.items():
        fap = fap_key(key, what)
        number = whole(value, f"{what}'s FAP {fap}", StoredShapeError)
        problem = beyond_bound(fap, number)
        if problem:
            notes.append(f"{what} is {OUTSIDE}: {problem}")
        values[fap] = number
    return MappingProxyType(dict(sorted(values.items()))), tuple(notes)
