"""Profiles: immutable maps from FAP number to an integer range of variation [lo, hi].

A profile is what the rules read and write and what experts approve, so a bad one must be refused at
the door, with a message that names the profile and the FAP, rather than surface downstream as a
strange face or a file a player cannot read.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from .errors import ProfileError, brief
from .faps import FAPS, HIGH_LEVEL, UNIDIRECTIONAL
from .values import BOUNDS, beyond_bound, whole

Range = tuple[int, int]


def round_half_away(x: float) -> int:
    """Round half away from zero, as the rules round their bounds, unlike Python's round-half-to-even."""
    return int(math.copysign(math.floor(abs(x) + 0.5), x))


def centre(rng: tuple[float, float]) -> float:
    return (rng[0] + rng[1]) / 2.0


def centre_value(rng: tuple[float, float]) -> int:
    """The FAP value that shows a range's centre: rounded half away from zero like every bound, so
    the app and the command line show the same face for [-151, -110] (-131, not -130)."""
    return round_half_away(centre(rng))


def centre_values(faps: Mapping[int, tuple[float, float]]) -> dict[int, int]:
    """A profile's face at the centres of its ranges: what is shown (and judged, studied, drawn)
    for a candidate without samples, a library profile, a context face."""
    return {fap: centre_value(rng) for fap, rng in faps.items()}


def length(rng: tuple[float, float]) -> float:
    return rng[1] - rng[0]


def ranges_to_dict(faps: Mapping[int, Range]) -> dict[str, list[int]]:
    """Ranges in the JSON shape of every file and column that holds them: ``{"3": [lo, hi]}``."""
    return {str(k): [lo, hi] for k, (lo, hi) in faps.items()}


def fap_key(key: Any, name: str) -> int:
    """A low-level FAP number (3-68) from a JSON key (\"3\"), a number or \"F3\"; ``name`` is the
    profile (or other owner) the message names."""
    if type(key) is str and key.isascii() and key.isdigit():
        key = int(key)  # a JSON key
    if type(key) is int and key in FAPS and key not in HIGH_LEVEL:
        return key  # the common case, without building a message
    where = f"profile {brief(name)}"
    if isinstance(key, bool):
        raise ProfileError(f"{where}: {key!r} is not a FAP number")
    if isinstance(key, str):
        text = key.strip()
        if text.upper().startswith("F"):
            text = text[1:]
        if not (text.isascii() and text.isdigit()):
            raise ProfileError(f"{where}: {brief(key)} is not a FAP number")
        key = int(text)
    if not isinstance(key, int):
        raise ProfileError(f"{where}: {brief(key)} is not a FAP number")
    if key not in FAPS:
        raise ProfileError(f"{where}: FAP {key} does not exist (FAPs are 1-68)")
    if key in HIGH_LEVEL:
        raise ProfileError(
            f"{where}: FAP {key} ({FAPS[key].name}) is high level; profiles hold FAPs 3-68 only"
        )
    return key


def check_range(name: str, fap: Any, rng: Any) -> tuple[int, Range]:
    """Validate one (FAP, [lo, hi]) entry of profile ``name`` and return it normalised: whole
    numbers, lo <= hi, within the FAP's bound (:data:`~fapreview.core.values.BOUNDS`), and not
    below 0 for a unidirectional FAP."""
    num = fap_key(fap, name)
    if isinstance(rng, (list, tuple)) and len(rng) == 2 and type(rng[0]) is int and type(rng[1]) is int:
        lo, hi = rng  # the common case, without building a message
        bound = BOUNDS[num]
        if -bound <= lo <= hi <= bound and (lo >= 0 or num not in UNIDIRECTIONAL):
            return num, (lo, hi)
    where = f"profile {brief(name)}, FAP {num} ({FAPS[num].name})"
    if isinstance(rng, (str, bytes, Mapping)) or not hasattr(rng, "__getitem__") \
            or not hasattr(rng, "__len__") or len(rng) != 2:
        raise ProfileError(f"{where}: a range is two numbers [lo, hi], got {brief(rng)}")
    lo = whole(rng[0], f"{where}: lower bound", ProfileError)
    hi = whole(rng[1], f"{where}: upper bound", ProfileError)
    if lo > hi:
        raise ProfileError(f"{where}: lower bound {lo} is above upper bound {hi}")
    problem = beyond_bound(num, lo) or beyond_bound(num, hi)
    if problem:
        raise ProfileError(f"profile {brief(name)}: {problem}")
    if num in UNIDIRECTIONAL and lo < 0:
        raise ProfileError(
            f"{where}: this FAP is unidirectional and cannot go below 0, got [{lo}, {hi}]"
        )
    return num, (lo, hi)


@dataclass(frozen=True)
class Profile:
    """A named set of FAP ranges with where its numbers came from.

    ``faps`` is read-only and sorted by FAP number; construct through :meth:`create` (or pass
    already-valid data) so every instance is valid.
    """

    name: str
    faps: Mapping[int, Range]
    archetype: str | None = None
    index: int | None = None
    provenance: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        checked: dict[int, Range] = {}
        for key, rng in self.faps.items():
            num, checked_range = check_range(self.name, key, rng)
            if num in checked:
                raise ProfileError(f"profile {brief(self.name)}: FAP {num} ({FAPS[num].name}) is "
                                   f"given twice (the later {brief(key)} would silently win)")
            checked[num] = checked_range
        object.__setattr__(self, "faps", MappingProxyType(dict(sorted(checked.items()))))
        object.__setattr__(self, "provenance", MappingProxyType(dict(self.provenance)))

    @classmethod
    def create(
        cls,
        name: str,
        faps: Mapping[Any, Any],
        archetype: str | None = None,
        index: int | None = None,
        provenance: Mapping[str, Any] | None = None,
    ) -> Profile:
        return cls(name, dict(faps), archetype, index, dict(provenance or {}))

    def __iter__(self) -> Iterator[int]:
        return iter(self.faps)

    def __len__(self) -> int:
        return len(self.faps)

    def __contains__(self, fap: object) -> bool:
        return fap in self.faps

    def __getitem__(self, fap: int) -> Range:
        return self.faps[fap]
