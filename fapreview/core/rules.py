"""The paper's four rules (and the same-category rule) that merge two archetype profiles.

Every output FAP carries a :class:`TraceEntry` (rule, input ranges, r1, r2, w1, w2, result): users
judge a candidate better when they can see why it looks as it does. The arithmetic
stays in floats until the very end, where bounds are rounded half away from zero and unidirectional
FAPs are clipped at 0.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from .errors import RuleError
from .faps import FAPS, UNIDIRECTIONAL
from .profile import Profile, Range, centre, length, round_half_away
from .ruleset import PARAMETERS
from .values import BOUNDS

FloatRange = tuple[float, float]

RULE2 = "rule 2"
RULE3 = "rule 3"
RULE4 = "rule 4"
SAME_CATEGORY = "same category"
#: The rule set parameters each rule uses, which its trace names with their values.
USES: Mapping[str, tuple[str, ...]] = MappingProxyType({
    rule: tuple(p.name for p in PARAMETERS if rule in p.rules)
    for rule in (RULE2, RULE3, RULE4, SAME_CATEGORY)})
NO_PARAMS: Mapping[str, float] = MappingProxyType({})


@dataclass(frozen=True)
class TraceEntry:
    """Why one FAP of a candidate has the range it has (``result`` None: the FAP was dropped)."""

    fap: int
    rule: str
    inputs: tuple[Range | None, Range | None]
    r: tuple[float | None, float | None]
    w: tuple[float | None, float | None]
    raw: FloatRange | None
    result: Range | None
    notes: tuple[str, ...] = ()
    #: The rule set's parameters the rule used, by name (none for an expert's correction, and
    #: for entries stored before rule sets were named).
    params: Mapping[str, float] = field(default_factory=lambda: NO_PARAMS)

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "rule": self.rule,
            "inputs": [list(x) if x is not None else None for x in self.inputs],
            "r1": self.r[0], "r2": self.r[1],
            "w1": self.w[0], "w2": self.w[1],
            "raw": list(self.raw) if self.raw is not None else None,
            "result": list(self.result) if self.result is not None else None,
            "notes": list(self.notes),
        }
        if self.params:
            out["params"] = dict(self.params)
        return out


@dataclass(frozen=True)
class Factors:
    """The numbers one merge uses: activation ratios r_i and arc weights w_i, rule 2's length
    factor and rule 4's factor; ``params`` the rule set's values by name, for the trace."""

    r1: float
    r2: float
    w1: float
    w2: float
    length_factor: float = 1.0
    notes: tuple[str, ...] = field(default=())
    rule4_factor: float = 0.5
    params: Mapping[str, float] = field(default_factory=lambda: NO_PARAMS)

    def used(self, rule: str) -> Mapping[str, float]:
        """The parameters ``rule`` used, by name, when the merge was given them."""
        if not self.params:
            return NO_PARAMS
        return MappingProxyType({name: self.params[name] for name in USES[rule]})


def scale(r: float, rng: FloatRange) -> FloatRange:
    """r * X as an interval (a negative r turns it around)."""
    a, b = r * rng[0], r * rng[1]
    return (min(a, b), max(a, b))


def sign(rng: FloatRange) -> int:
    """The sign of a range is the sign of its centre: how the rules tell an increase from a decrease."""
    c = centre(rng)
    return (c > 0) - (c < 0)


def same_sign(x1: FloatRange, x2: FloatRange) -> bool:
    """A range centred on 0 agrees with either sign."""
    return sign(x1) * sign(x2) >= 0


def rule2(x1: FloatRange, x2: FloatRange, f: Factors) -> FloatRange:
    """Weighted translation: centres kept, lengths scaled by |r_i| (and the length factor)."""
    s1 = abs(f.r1) * length(x1) * f.length_factor
    s2 = abs(f.r2) * length(x2) * f.length_factor
    s = f.w1 * s1 + f.w2 * s2
    c = f.w1 * centre(x1) + f.w2 * centre(x2)
    return (c - s / 2.0, c + s / 2.0)


def rule3(x1: FloatRange, x2: FloatRange, f: Factors) -> FloatRange | None:
    """Contradicting signs: the intersection of r1*X1 and r2*X2, None when it is empty."""
    a, b = scale(f.r1, x1), scale(f.r2, x2)
    lo, hi = max(a[0], b[0]), min(a[1], b[1])
    return (lo, hi) if lo <= hi else None


def rule4(x: FloatRange, r: float, factor: float = 0.5) -> FloatRange:
    """In one profile only: averaged with the neutral face, (r / 2) * X (``factor``: the 1/2)."""
    return scale(r * factor, x)


def finish(fap: int, raw: FloatRange | None) -> tuple[Range | None, tuple[str, ...]]:
    """Clip at the FAP's bound (:data:`~fapreview.core.values.BOUNDS`, which only an extreme
    activation ratio can pass), round half away from zero, then clip unidirectional FAPs at 0;
    every clip is noted."""
    if raw is None:
        return None, ("dropped: the intersection is empty",)
    if math.isnan(raw[0]) or math.isnan(raw[1]):
        raise RuleError(f"FAP {fap} ({FAPS[fap].name}): the rules make no number (NaN); an "
                        "activation ratio is too large")
    notes: tuple[str, ...] = ()
    bound = BOUNDS[fap]
    if raw[0] < -bound or raw[1] > bound:
        notes = (f"clipped at fapreview's bound for {FAPS[fap].name}, +-{bound}: the rules make "
                 f"[{raw[0]:.4g}, {raw[1]:.4g}]",)
        raw = (min(max(raw[0], -bound), bound), min(max(raw[1], -bound), bound))
    lo, hi = round_half_away(raw[0]), round_half_away(raw[1])
    if lo > hi:  # rounding cannot do this, but an intersection of width < 1 can round oddly
        return None, ("dropped: the range vanished when rounded",)
    if fap in UNIDIRECTIONAL and lo < 0:
        lo, hi = max(lo, 0), max(hi, 0)
        if hi == 0:
            return None, (*notes, f"dropped: unidirectional {FAPS[fap].name} clipped to [0, 0]")
        notes += (f"clipped at 0: {FAPS[fap].name} is unidirectional",)
    return (lo, hi), notes


def merge(p1: Profile, p2: Profile, f: Factors) -> tuple[dict[int, Range], dict[int, TraceEntry]]:
    """Rules 1-4 over the union of both profiles' FAPs (rule 1)."""
    faps: dict[int, Range] = {}
    trace: dict[int, TraceEntry] = {}
    for fap in sorted(set(p1.faps) | set(p2.faps)):
        x1, x2 = p1.faps.get(fap), p2.faps.get(fap)
        raw: FloatRange | None
        r: tuple[float | None, float | None]
        w: tuple[float | None, float | None]
        if x1 is not None and x2 is not None:
            if same_sign(x1, x2):
                rule, raw = RULE2, rule2(x1, x2, f)
            else:
                rule, raw = RULE3, rule3(x1, x2, f)
            r, w = (f.r1, f.r2), (f.w1, f.w2)
        elif x1 is not None:
            rule, raw, r, w = RULE4, rule4(x1, f.r1, f.rule4_factor), (f.r1, None), (None, None)
        else:
            assert x2 is not None
            rule, raw, r, w = RULE4, rule4(x2, f.r2, f.rule4_factor), (None, f.r2), (None, None)
        result, notes = finish(fap, raw)
        trace[fap] = TraceEntry(fap, rule, (x1, x2), r, w, raw, result, f.notes + notes,
                                f.used(rule))
        if result is not None:
            faps[fap] = result
    return faps, trace


def same_category(p: Profile, r: float, notes: tuple[str, ...] = (), by: float | None = None,
                  params: Mapping[str, float] = NO_PARAMS
                  ) -> tuple[dict[int, Range], dict[int, TraceEntry]]:
    """A word of an archetype's own category (terrified from fear), or a point on its angle:
    X_I = r * X_A for every FAP (``by``: the scale when the rule set makes it other than r);
    ``notes`` go into every FAP's trace, and ``params`` (the rule set's, by name) too."""
    faps: dict[int, Range] = {}
    trace: dict[int, TraceEntry] = {}
    used = MappingProxyType({n: params[n] for n in USES[SAME_CATEGORY]}) if params else NO_PARAMS
    for fap, x in p.faps.items():
        raw = scale(r if by is None else by, x)
        result, own = finish(fap, raw)
        trace[fap] = TraceEntry(fap, SAME_CATEGORY, (x, None), (r, None), (None, None), raw,
                                result, notes + own, used)
        if result is not None:
            faps[fap] = result
    return faps, trace
