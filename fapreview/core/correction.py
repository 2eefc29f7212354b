"""An expert's correction of a profile, as data: ranges set or added, FAPs dropped, values of the
sample on screen edited, and why.

The paper's final profiles were corrected by people (its Table 2 is not what its rules give), so a
correction is a first-class object: it is checked exactly as the core checks any profile, applied
to a parent to give a new profile, and kept as a diff beside the revision it made, so that the
export can show the whole chain from the rules to each correction.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from .errors import FapreviewError, ProfileError
from .faps import FAPS, HIGH_LEVEL, fap_number
from .profile import Profile, Range, centre_value, check_range
from .values import fap_value

MAX_REASON = 2000


class CorrectionError(FapreviewError, ValueError):
    """A correction that cannot be applied; the message names the FAP and says why."""


def low_level(key: int | str, what: str) -> int:
    """The FAP number of ``key`` (a number or a name), refused unless it is one of FAPs 3-68, which
    a profile holds; ``what`` opens the message."""
    try:
        num = fap_number(key)
    except FapreviewError as err:
        raise CorrectionError(f"{what}: {err}") from None
    if num in HIGH_LEVEL:
        raise CorrectionError(f"{what}: FAP {num} ({FAPS[num].name}) is high level; a profile "
                              "holds FAPs 3-68")
    return num


@dataclass(frozen=True)
class FapChange:
    """One FAP's range before and after (None: absent on that side)."""

    fap: int
    before: Range | None
    after: Range | None

    @property
    def kind(self) -> str:
        return "added" if self.before is None else "dropped" if self.after is None else "changed"

    def as_dict(self) -> dict[str, Any]:
        return {"fap": self.fap, "name": FAPS[self.fap].name, "kind": self.kind,
                "before": None if self.before is None else list(self.before),
                "after": None if self.after is None else list(self.after)}

    def __str__(self) -> str:
        def fmt(r: Range | None) -> str:
            return "-" if r is None else f"[{r[0]}, {r[1]}]"

        return f"FAP {self.fap} ({FAPS[self.fap].name}): {fmt(self.before)} -> {fmt(self.after)}"


def diff_profiles(before: Mapping[int, Range], after: Mapping[int, Range]) -> tuple[FapChange, ...]:
    """Every FAP whose range differs, in FAP order."""
    return tuple(FapChange(f, before.get(f), after.get(f))
                 for f in sorted(set(before) | set(after)) if before.get(f) != after.get(f))


@dataclass(frozen=True)
class Correction:
    """What an expert changes: ``ranges`` sets (or adds) FAP ranges, ``drop`` removes FAPs,
    ``values`` edits the sample on screen; ``reason`` is required, since a correction without a
    why cannot be judged by the next expert."""

    reason: str
    ranges: Mapping[int, Range] = field(default_factory=dict)
    drop: frozenset[int] = frozenset()
    values: Mapping[int, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        reason = (self.reason or "").strip()
        if not reason:
            raise CorrectionError("a correction needs a reason: say why the profile changes"
                                  ).answered_by("reason")
        if len(reason) > MAX_REASON:
            raise CorrectionError(f"the reason is {len(reason)} characters; keep it under {MAX_REASON}")
        ranges = {}
        for key, rng in self.ranges.items():
            num = low_level(key, f"the range of FAP {key}")
            try:
                _, ranges[num] = check_range("the correction", num, rng)
            except ProfileError as err:
                raise CorrectionError(f"the range of FAP {num}: {without_prefix(err)}") from None
        drop = frozenset(low_level(k, f"dropping FAP {k}") for k in self.drop)
        both = sorted(drop & set(ranges))
        if both:
            raise CorrectionError(f"FAP {both[0]} is both set and dropped; choose one")
        values = {}
        for key, value in self.values.items():
            num = low_level(key, f"the value of FAP {key}")
            if num in drop:
                raise CorrectionError(f"FAP {num} is dropped, so the sample cannot keep a value for it")
            values[num] = fap_value(num, value, f"the value of FAP {num}", CorrectionError)
        object.__setattr__(self, "reason", reason)
        object.__setattr__(self, "ranges", MappingProxyType(dict(sorted(ranges.items()))))
        object.__setattr__(self, "drop", drop)
        object.__setattr__(self, "values", MappingProxyType(dict(sorted(values.items()))))

    def apply(self, profile: Profile, name: str, provenance: Mapping[str, Any]) -> Profile:
        """The corrected profile; refuses a drop of a FAP the profile lacks."""
        missing = sorted(self.drop - set(profile.faps))
        if missing:
            raise CorrectionError(f"FAP {missing[0]} ({FAPS[missing[0]].name}) is not in "
                                  f"{profile.name!r}, so it cannot be dropped")
        faps = {f: r for f, r in profile.faps.items() if f not in self.drop}
        faps.update(self.ranges)
        if not faps:
            raise CorrectionError("the correction drops every FAP: a profile needs at least one")
        return Profile.create(name, faps, profile.archetype, profile.index, provenance)

    def sample(self, corrected: Profile, on_screen: Mapping[int, int]) -> dict[int, int]:
        """The sample on screen after the edit: a value for every FAP of the corrected profile
        (the edited one, else the sample's own, else the centre of an added range), each inside
        its corrected range."""
        for fap in self.values:
            if fap not in corrected.faps:
                raise CorrectionError(f"the value of FAP {fap}: FAP {fap} ({FAPS[fap].name}) is "
                                      "not in the corrected profile; add its range"
                                      ).answered_by("range")
        out = {f: self.values.get(f, on_screen.get(f, centre_value(r)))
               for f, r in corrected.faps.items()}
        for fap, value in out.items():
            lo, hi = corrected.faps[fap]
            if not lo <= value <= hi:
                edited = fap in self.values
                raise CorrectionError(f"FAP {fap} ({FAPS[fap].name}): the sample's value {value} is "
                                      f"outside the corrected range [{lo}, {hi}]"
                                      + ("" if edited else "; set its value too")
                                      ).answered_by(*(() if edited else ("value",)))
        return out

    def revise(self, parent: Profile, name: str, provenance: Mapping[str, Any],
               on_screen: Mapping[int, int] | None = None) -> Revised:
        """The corrected profile, what changed, and the edited sample (when values were edited:
        ``on_screen`` is the sample they edit). A correction that changes nothing is refused."""
        profile = self.apply(parent, name, provenance)
        changes = diff_profiles(parent.faps, profile.faps)
        sample = None
        if self.values:
            if on_screen is None:
                raise CorrectionError("an edited value belongs to a sample: correct a sample, "
                                      "not a whole candidate").answered_by("a sample")
            sample = self.sample(profile, on_screen)
            if not changes and all(on_screen.get(f) == v for f, v in self.values.items()):
                sample = None
        if not changes and sample is None:
            raise CorrectionError("the correction changes nothing: every range and value is as "
                                  "it was")
        return Revised(profile, changes, sample)

    def as_dict(self) -> dict[str, Any]:
        return {"reason": self.reason,
                "set": {str(f): list(r) for f, r in self.ranges.items()},
                "drop": sorted(self.drop),
                "values": {str(f): v for f, v in self.values.items()}}


@dataclass(frozen=True)
class Revised:
    """A correction applied: the new profile, its diff from the parent, and the edited sample
    (None when no value was edited)."""

    profile: Profile
    changes: tuple[FapChange, ...]
    sample: Mapping[int, int] | None


def without_prefix(err: Exception) -> str:
    """A profile check's message without its "profile 'the correction', " opening."""
    return re.sub(r"^profile 'the correction'[,:] ", "", str(err))
