"""Rule sets: every number the rules decide with, named, with bounds and a provenance.

The paper's rules leave constants and choices open (which archetype weighs more along the arc,
the activation scale of the ratios, the garbled "1/3" of rule 2, the "/ 2" of rule 4, how a word
of an archetype's own category scales its FAPs). A :class:`RuleSet` names each of them as a
continuous parameter (:data:`PARAMETERS`), plus the two choices that cannot be continuous (the
angle's form and whether activations are taken as magnitudes). fapreview's defaults and the
paper's literal text are two built-in sets (:data:`DEFAULT`, :data:`LITERAL`) that give exactly
the candidates the options always gave; ``fapreview rules fit`` estimates a set from what a panel
corrected and approved (docs/rules.md).

A set may hold overrides for one pair of archetypes (``"fear+sadness"``) or one archetype's own
category (``"fear"``). Its digest covers what makes candidates (parameters, choices, overrides),
not its name or provenance, so two files that generate alike have one digest.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from functools import cached_property
from pathlib import Path
from types import MappingProxyType
from typing import Any

from .datafile import canonical_sha256, dumps, parse_json, read_text
from .errors import FapreviewError, brief
from .wheel import SCALE_LIMIT

FORMAT = "fapreview-rules"
VERSION = 1
#: A rule set's name: what the store keys it by and the command line types.
NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}")
ANGLE_FORMS: tuple[str, ...] = ("atan2", "atan")


class RuleSetError(FapreviewError, ValueError):
    """A rule set file or value that cannot be used; the message names the file and the field."""


@dataclass(frozen=True)
class Parameter:
    """One named number of the rules: its default (fapreview's reading), its value in the paper's
    literal text, what values it may take, the narrower span a fit searches, the rules that use
    it and what it means."""

    name: str
    default: float
    literal: float
    allowed: tuple[float, float]
    fitted: tuple[float, float]
    rules: tuple[str, ...]
    meaning: str
    #: Whether the allowed span excludes its lower end (a factor of 0 would erase the face).
    open_low: bool = False


PARAMETERS: tuple[Parameter, ...] = (
    Parameter("weight_start", 0.0, 1.0, (0.0, 1.0), (0.0, 1.0), ("rule 2",),
              "w2, the second archetype's weight, at t = 0 (the first archetype's angle); w1 = 1 - w2"),
    Parameter("weight_end", 1.0, 0.0, (0.0, 1.0), (0.0, 1.0), ("rule 2",),
              "w2 at t = 1 (the second archetype's angle); between the two ends w2 is linear in t"),
    Parameter("activation_shift", 4.0, 0.0, (0.0, 20.0), (SCALE_LIMIT + 0.1, 20.0),
              ("rule 2", "rule 3", "rule 4", "same category"),
              "act(a) = a + shift in every activation ratio r = act(a_I) / act(a_A): 4 puts the "
              "-3..+3 scale on 1..7, 0 is the paper's signed scale"),
    Parameter("length_factor", 1.0, 1 / 3, (0.0, 10.0), (0.05, 10.0), ("rule 2",),
              "rule 2's lengths s_i = factor * |r_i| * length(X_i) (the paper's garbled '1/3')",
              open_low=True),
    Parameter("rule4_factor", 0.5, 0.5, (0.0, 2.0), (0.01, 2.0), ("rule 4",),
              "rule 4's X_I = factor * r_i * X_i: 1/2 averages with the neutral face",
              open_low=True),
    Parameter("category_power", 1.0, 1.0, (0.0, 5.0), (0.0, 5.0), ("same category",),
              "a word of an archetype's own category: X_I = r^power * X_A (1: r itself)"),
)
BY_NAME: Mapping[str, Parameter] = MappingProxyType({p.name: p for p in PARAMETERS})
NAMES: tuple[str, ...] = tuple(BY_NAME)
#: The parameters that tell the two archetypes of a pair apart (swapped when the pair is).
WEIGHT_NAMES = ("weight_start", "weight_end")


def _number(value: Any, name: str, where: str) -> float:
    """``value`` as the parameter ``name``: a finite number inside its allowed span."""
    spec = BY_NAME[name]
    lo, hi = spec.allowed
    ok = not isinstance(value, bool) and isinstance(value, (int, float))
    try:
        ok = ok and math.isfinite(value) and (lo < value if spec.open_low else lo <= value) \
            and value <= hi
    except OverflowError:
        ok = False
    if not ok:
        span = f"more than {lo:g} and at most {hi:g}" if spec.open_low else f"from {lo:g} to {hi:g}"
        raise RuleSetError(f"{where}: {name} must be a number {span}, got {brief(value)}")
    return float(value)


@dataclass(frozen=True)
class Params:
    """A value for every parameter of :data:`PARAMETERS` (the defaults unless given)."""

    weight_start: float = 0.0
    weight_end: float = 1.0
    activation_shift: float = 4.0
    length_factor: float = 1.0
    rule4_factor: float = 0.5
    category_power: float = 1.0

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, _number(getattr(self, f.name), f.name, "a rule set"))

    def as_dict(self) -> dict[str, float]:
        return {name: getattr(self, name) for name in NAMES}

    def values(self) -> tuple[float, ...]:
        return tuple(getattr(self, name) for name in NAMES)

    @classmethod
    def from_values(cls, values: Any) -> Params:
        return cls(**{name: float(v) for name, v in zip(NAMES, values, strict=True)})

    def weights(self, t: float) -> tuple[float, float]:
        """(w1, w2) at ``t`` along the arc; each written out in full (not 1 - the other), so that
        the default and the literal sets give the paper's t and 1 - t to the last bit."""
        s, e = self.weight_start, self.weight_end
        return (1.0 - s) + (s - e) * t, s + (e - s) * t

    def act(self, a: float, magnitude: bool = False) -> float:
        """act(a): the activation on the set's scale (a magnitude when ``magnitude``)."""
        value = a + self.activation_shift
        return abs(value) if magnitude else value

    def category_scale(self, r: float) -> float:
        """How much a word of an archetype's own category scales its FAPs: r^power (signed)."""
        if self.category_power == 1.0:
            return r
        return math.copysign(abs(r) ** self.category_power, r)


def params_from_dict(raw: Any, where: str) -> Params:
    """Parameters from JSON (``{"length_factor": 0.5, ...}``); a missing one keeps its default,
    an unknown one is refused."""
    values = Params().as_dict()
    values.update({k: _number(v, k, where) for k, v in _known(raw, where).items()})
    return Params(**values)


def _known(raw: Any, where: str) -> Mapping[str, Any]:
    """``raw`` if it is an object whose keys all name parameters."""
    if not isinstance(raw, Mapping):
        raise RuleSetError(f"{where}: the parameters are an object, got {brief(raw)}")
    unknown = sorted(set(raw) - set(NAMES), key=str)
    if unknown:
        raise RuleSetError(f"{where}: {brief(unknown[0])} is not a parameter of the rules (they "
                           f"are {', '.join(NAMES)})")
    return raw


def pair_key(pair: tuple[str, ...]) -> str:
    """``fear+sadness`` for a pair, ``fear`` for an archetype's own category."""
    return "+".join(pair)


@dataclass(frozen=True)
class RuleSet:
    """Named parameters, the two discrete choices, overrides per pair or category, provenance."""

    name: str
    params: Params = field(default_factory=Params)
    angle: str = "atan2"
    magnitude: bool = False
    pairs: Mapping[str, Mapping[str, float]] = field(default_factory=dict)
    provenance: Mapping[str, Any] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not NAME.fullmatch(self.name):
            raise RuleSetError(f"a rule set's name is 1-64 letters, digits, '.', '_' or '-' "
                               f"(starting with a letter or digit), got {brief(self.name)}")
        if self.angle not in ANGLE_FORMS:
            raise RuleSetError(f"rule set {self.name}: angle must be one of "
                               f"{', '.join(ANGLE_FORMS)}, got {brief(self.angle)}")
        if not isinstance(self.magnitude, bool):
            raise RuleSetError(f"rule set {self.name}: activation_magnitude is true or false, "
                               f"got {brief(self.magnitude)}")
        if not isinstance(self.pairs, Mapping):
            raise RuleSetError(f"rule set {self.name}: pairs is an object of pair -> parameters, "
                               f"got {brief(self.pairs)}")
        pairs = {}
        for key, raw in dict(self.pairs).items():
            where = f"rule set {self.name}, pair {brief(key)}"
            if not isinstance(key, str) or not all(key.split("+")) or key.count("+") > 1:
                raise RuleSetError(f"{where}: a key names a pair (fear+sadness) or one archetype")
            pairs[key] = MappingProxyType({k: _number(v, k, where)
                                           for k, v in sorted(_known(raw, where).items())})
        object.__setattr__(self, "pairs", MappingProxyType(dict(sorted(pairs.items()))))
        object.__setattr__(self, "provenance", MappingProxyType(dict(self.provenance)))

    def generative(self) -> dict[str, Any]:
        """What makes candidates, in JSON form: the digest's input."""
        return {"parameters": self.params.as_dict(), "angle": self.angle,
                "activation_magnitude": self.magnitude,
                "pairs": {k: dict(v) for k, v in self.pairs.items()}}

    @cached_property
    def digest(self) -> str:
        return canonical_sha256(self.generative())

    def generates_as(self, other: RuleSet) -> bool:
        return self.generative() == other.generative()

    def params_for(self, pair: tuple[str, ...]) -> tuple[Params, str | None]:
        """The parameters for ``pair`` (or one archetype's category) and the override key that
        gave them (None: the set's own). An override fitted for ``fear+sadness`` serves
        ``sadness+fear`` mirrored."""
        own = self.pairs.get(pair_key(pair))
        if own is not None:
            return replace(self.params, **own), pair_key(pair)
        reverse = pair_key(tuple(reversed(pair)))
        other = self.pairs.get(reverse) if len(pair) == 2 else None
        if other is None:
            return self.params, None
        found = replace(self.params, **{k: v for k, v in other.items() if k not in WEIGHT_NAMES})
        if any(k in other for k in WEIGHT_NAMES):
            theirs = replace(self.params, **other)  # the weights in the override's own order
            found = replace(found, weight_start=1.0 - theirs.weight_end,
                            weight_end=1.0 - theirs.weight_start)
        return found, reverse

    def request_dict(self) -> dict[str, Any]:
        """The set as a request records it: name, digest and what makes candidates (no
        provenance, which may be long), enough to make the same candidates again."""
        return {"name": self.name, "digest": self.digest, **self.generative()}

    def to_dict(self) -> dict[str, Any]:
        """The file form."""
        return {"format": FORMAT, "version": VERSION, "name": self.name, **self.generative(),
                "provenance": dict(self.provenance)}

    def text(self) -> str:
        return dumps(self.to_dict())

    @property
    def label(self) -> str:
        """``panel-2025 (sha256 1a2b3c4d5e6f)``: how listings and traces name the set."""
        return f"{self.name} (sha256 {self.digest[:12]})"




# --------------------------------------------------------------------------- the two built-ins

DEFAULT = RuleSet("default", Params(), provenance={
    "source": "fapreview's reading of the paper's rules (docs/rules.md): proximity weights, "
              "activations shifted by 4, rule 2's lengths unscaled, rule 4 halved"})
LITERAL = RuleSet("literal", Params(**{p.name: p.literal for p in PARAMETERS}), angle="atan",
                  provenance={"source": "the paper's rules as printed (Raouzaiou et al., section "
                                        "3; docs/rules.md): tan^-1(a/e), w1 = t, signed "
                                        "activations, s = 1/3 t(X)"})
BUILT_IN: Mapping[str, RuleSet] = MappingProxyType({DEFAULT.name: DEFAULT, LITERAL.name: LITERAL})
#: The name of a set made from a request's options that is neither built-in.
FROM_OPTIONS = "options"

_WEIGHTS = {"proximity": (0.0, 1.0), "as-printed": (1.0, 0.0)}
_ACTIVATIONS = {"shifted": (4.0, False), "signed": (0.0, False), "magnitude": (0.0, True)}


def from_options(weights: str, activation: str, angle: str, length_factor: float) -> RuleSet:
    """The set that the request options ``weights``, ``activation``, ``angle`` and
    ``length_factor`` have always meant: :data:`DEFAULT` or :data:`LITERAL` when they are those,
    else a set named :data:`FROM_OPTIONS`."""
    start, end = _WEIGHTS[weights]
    shift, magnitude = _ACTIVATIONS[activation]
    params = Params(weight_start=start, weight_end=end, activation_shift=shift,
                    length_factor=length_factor)
    for built in BUILT_IN.values():
        if built.params == params and built.angle == angle and built.magnitude == magnitude:
            return built
    return RuleSet(FROM_OPTIONS, params, angle, magnitude, provenance={
        "source": f"the request's options: weights={weights}, activation={activation}, "
                  f"angle={angle}, length factor {length_factor:g}"})


def as_options(rule_set: RuleSet) -> dict[str, Any] | None:
    """The request options that mean ``rule_set``, when some do (no override, rule 4 halved,
    same-category words scaled by r, weights and activation scale of an option); else None."""
    p = rule_set.params
    weights = next((k for k, v in _WEIGHTS.items() if v == (p.weight_start, p.weight_end)), None)
    activation = next((k for k, v in _ACTIVATIONS.items()
                       if v == (p.activation_shift, rule_set.magnitude)), None)
    if rule_set.pairs or weights is None or activation is None or p.rule4_factor != 0.5 \
            or p.category_power != 1.0:
        return None
    return {"weights": weights, "activation": activation, "angle": rule_set.angle,
            "length_factor": p.length_factor}


# ------------------------------------------------------------------------------ reading

_REQUEST_KEYS = {"name", "digest", "parameters", "angle", "activation_magnitude", "pairs"}
_FILE_KEYS = (_REQUEST_KEYS - {"digest"}) | {"format", "version", "provenance"}


def _body(raw: Mapping[str, Any], where: str, provenance: Mapping[str, Any]) -> RuleSet:
    name = raw.get("name")
    try:
        return RuleSet(name if isinstance(name, str) else brief(name),
                       params_from_dict(raw.get("parameters", {}), where),
                       raw.get("angle", "atan2"), raw.get("activation_magnitude", False),
                       raw.get("pairs", {}), provenance)
    except RuleSetError as err:
        raise RuleSetError(f"{where}: {err}" if not str(err).startswith(where) else str(err)) \
            from None


def parse_rule_set(text: str, origin: str) -> RuleSet:
    """A rule set file's text, refused with a one-line message when it is not one fapreview
    can use: malformed JSON (as every data file, :func:`~fapreview.core.datafile.parse_json`),
    another version, an unknown key or parameter, a value outside its span, no provenance."""
    data = parse_json(text, origin, FORMAT, "rule set", RuleSetError)
    if data.get("version") != VERSION:
        raise RuleSetError(f"{origin}: a rule set of version {brief(data.get('version'))}; this "
                           f"fapreview reads version {VERSION}")
    unknown = sorted(set(data) - _FILE_KEYS, key=str)
    if unknown:
        raise RuleSetError(f"{origin}: {brief(unknown[0])} is not part of a rule set (it holds "
                           f"{', '.join(sorted(_FILE_KEYS))})")
    provenance = data.get("provenance")
    if not isinstance(provenance, Mapping) or not isinstance(provenance.get("source"), str) \
            or not provenance["source"].strip():
        raise RuleSetError(f"{origin}: a rule set must record its provenance ('source', a text "
                           "that says where its numbers came from)")
    return _body(data, origin, provenance)


def from_request_dict(raw: Any, where: str = "the request's rule set") -> RuleSet:
    """The set a request recorded (:meth:`RuleSet.request_dict`), its digest checked."""
    if isinstance(raw, RuleSet):
        return raw
    if not isinstance(raw, Mapping):
        raise RuleSetError(f"{where} is an object, got {brief(raw)}")
    unknown = sorted(set(raw) - _REQUEST_KEYS, key=str)
    if unknown:
        raise RuleSetError(f"{where}: {brief(unknown[0])} is not part of a request's rule set")
    found = _body(raw, where, {"source": "recorded with a request"})
    if raw.get("digest") != found.digest:
        raise RuleSetError(f"{where}: its digest {brief(raw.get('digest'))} is not that of its "
                           f"parameters ({found.digest[:12]}...)")
    return found


def load_rule_set(spec: str | Path) -> RuleSet:
    """A built-in set by name (``default``, ``literal``) or a rule set file."""
    if isinstance(spec, str) and spec in BUILT_IN:
        return BUILT_IN[spec]
    path = Path(spec)
    if not path.exists() and isinstance(spec, str) and NAME.fullmatch(spec) and "." not in spec:
        raise RuleSetError(f"there is no rule set called {spec!r}: give a rule set file, or one "
                           f"of {', '.join(BUILT_IN)} (a set stored in a review is named with "
                           "--db)")
    return parse_rule_set(read_text(path, "rule set file", RuleSetError), str(path))
