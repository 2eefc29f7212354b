"""What ``rules fit`` fits: the rules as a function of a rule set's parameters, over every FAP of
every approved profile at once (numpy arrays), so that a thousand profiles are predicted in
milliseconds.

An :class:`Example` is one approved profile as the fit reads it: the request's geometry (the
point's activation, the archetypes' activations, t along the arc), the rules' inputs per FAP
(the archetype ranges the rules' candidate was made from, as its trace records them) and the
approved ranges. :func:`rows` lays examples out as :class:`Rows`; :func:`predict` gives the
bounds the rules would make under given parameters, before rounding (the fit's residuals are
smooth where the rules are). It computes exactly what :mod:`fapreview.core.rules` computes
(``tests/core/test_fit_model.py`` holds them to each other), vectorised.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .faps import UNIDIRECTIONAL
from .profile import Range
from .rules import RULE2 as RULE2_NAME
from .rules import RULE3 as RULE3_NAME
from .rules import RULE4 as RULE4_NAME
from .rules import SAME_CATEGORY as SAME_CATEGORY_NAME
from .rules import same_sign
from .ruleset import NAMES, Params, RuleSet
from .values import BOUNDS

Floats = NDArray[np.float64]
#: The kinds of rows, by the rule that makes the FAP.
RULE2, RULE3, ONLY1, ONLY2, CATEGORY = range(5)
#: Where each parameter sits in a parameter vector (the order of :data:`~.ruleset.NAMES`).
INDEX: Mapping[str, int] = {name: i for i, name in enumerate(NAMES)}


@dataclass(frozen=True)
class Example:
    """One approved profile: ``pair`` (one archetype for its own category), the point's
    activation ``a_i``, the archetypes' ``anchors`` (their activations), ``t`` (None for a
    category), the rules' ``inputs`` per FAP (X1, X2; X alone for a category), the approved
    ``target`` ranges (a FAP the panel dropped is absent), the panel's ``weight``, and the ids a
    report names: ``key`` (``candidate 12``), the request (the unit left out in turn), the
    candidate, its revision and the verdicts that approved it."""

    key: str
    request_id: int
    candidate_id: int
    pair: tuple[str, ...]
    a_i: float
    anchors: tuple[float, ...]
    t: float | None
    inputs: Mapping[int, tuple[Range | None, Range | None]]
    target: Mapping[int, Range]
    weight: float = 1.0
    label: str = ""
    revision_id: int | None = None
    verdict_ids: tuple[int, ...] = ()
    root_id: int | None = None

    @property
    def is_category(self) -> bool:
        return len(self.pair) == 1

    @property
    def added(self) -> tuple[int, ...]:
        """FAPs the panel added that no rule makes (rule 1: only the archetypes' FAPs)."""
        return tuple(sorted(set(self.target) - set(self.inputs)))


@dataclass(frozen=True)
class Rows:
    """Every (example, FAP) the fit compares, as parallel arrays; ``example`` indexes the
    examples given, ``group`` the parameter vector each row uses."""

    example: NDArray[np.int64]
    fap: NDArray[np.int64]
    kind: NDArray[np.int64]
    x1: Floats  # (n, 2): lo, hi of X1 (X for a category); NaN when absent
    x2: Floats
    a_i: Floats
    a1: Floats
    a2: Floats
    t: Floats
    bound: Floats
    unidirectional: NDArray[np.bool_]
    target: Floats  # (n, 2): the approved lo, hi (0, 0 for a FAP the panel dropped)
    weight: Floats
    group: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, np.int64))

    def __len__(self) -> int:
        return int(self.fap.size)

    def take(self, keep: NDArray[np.bool_]) -> Rows:
        """The rows where ``keep`` is true."""
        return Rows(*(getattr(self, f)[keep] for f in _FIELDS))


_FIELDS = ("example", "fap", "kind", "x1", "x2", "a_i", "a1", "a2", "t", "bound", "unidirectional",
           "target", "weight", "group")
_NAN = (float("nan"), float("nan"))
_BOUNDS = np.array([float(BOUNDS.get(f, 0)) for f in range(69)])
_UNI = np.array([f in UNIDIRECTIONAL for f in range(69)])


def _kind(x1: Range | None, x2: Range | None, category: bool) -> int:
    if category:
        return CATEGORY
    if x1 is not None and x2 is not None:
        return RULE2 if same_sign(x1, x2) else RULE3
    return ONLY1 if x1 is not None else ONLY2


def rows(examples: Sequence[Example], groups: Sequence[int] | None = None) -> Rows:
    """The rows of ``examples``: one per FAP the rules make for it (its inputs' FAPs); a FAP the
    panel dropped is compared with the neutral face, (0, 0). ``groups``: the parameter vector of
    each example (all 0: one set for all)."""
    index, faps, kinds, x1s, x2s, targets, per_example = [], [], [], [], [], [], []
    for i, ex in enumerate(examples):
        category = ex.is_category
        for fap in sorted(ex.inputs):
            x1, x2 = ex.inputs[fap]
            index.append(i)
            faps.append(fap)
            kinds.append(_kind(x1, x2, category))
            x1s.append(x1 or _NAN)
            x2s.append(x2 or _NAN)
            targets.append(ex.target.get(fap, (0, 0)))
    for ex in examples:
        a1, a2 = (ex.anchors + (float("nan"),))[:2]
        per_example.append((ex.a_i, a1, a2, 0.0 if ex.t is None else ex.t, ex.weight))
    at = np.asarray(index, dtype=np.int64)
    fap_of = np.asarray(faps, dtype=np.int64)
    each = np.asarray(per_example, dtype=np.float64).reshape(-1, 5)[at]
    group = np.zeros(len(examples), np.int64) if groups is None else np.asarray(groups, np.int64)
    return Rows(at, fap_of, np.asarray(kinds, dtype=np.int64),
                np.asarray(x1s, dtype=np.float64).reshape(-1, 2),
                np.asarray(x2s, dtype=np.float64).reshape(-1, 2),
                each[:, 0], each[:, 1], each[:, 2], each[:, 3], _BOUNDS[fap_of], _UNI[fap_of],
                np.asarray(targets, dtype=np.float64).reshape(-1, 2), each[:, 4], group[at])


def _scaled(r: Floats, x: Floats) -> Floats:
    """r * X as intervals (a negative r turns them round)."""
    a, b = r * x[:, 0], r * x[:, 1]
    return np.stack([np.minimum(a, b), np.maximum(a, b)], axis=1)


def predict(r: Rows, theta: Floats, magnitude: bool = False) -> Floats:
    """The bounds (n, 2) the rules make for each row under the parameter vectors ``theta``
    (one row of :data:`~.ruleset.NAMES` values per group), before rounding; (0, 0) where they
    drop the FAP. Clipped at the FAP's bound and, for a unidirectional FAP, at 0, as
    :func:`fapreview.core.rules.finish` clips."""
    p = np.atleast_2d(theta)[r.group]
    ws, we, shift = p[:, INDEX["weight_start"]], p[:, INDEX["weight_end"]], \
        p[:, INDEX["activation_shift"]]

    def act(a: Floats) -> Floats:
        return np.abs(a + shift) if magnitude else a + shift

    with np.errstate(divide="ignore", invalid="ignore"):
        top = act(r.a_i)
        r1, r2 = top / act(r.a1), top / act(r.a2)
    w1, w2 = (1.0 - ws) + (ws - we) * r.t, ws + (we - ws) * r.t
    out = np.zeros((len(r), 2))
    k = r.kind
    _rule2(out, k == RULE2, r, (r1, r2, w1, w2), p[:, INDEX["length_factor"]])
    both = k == RULE3
    a, b = _scaled(r1[both], r.x1[both]), _scaled(r2[both], r.x2[both])
    lo, hi = np.maximum(a[:, 0], b[:, 0]), np.minimum(a[:, 1], b[:, 1])
    empty = lo > hi
    out[both] = np.where(empty[:, None], 0.0, np.stack([lo, hi], axis=1))
    factor = p[:, INDEX["rule4_factor"]]
    for kind, ratio, x in ((ONLY1, r1, r.x1), (ONLY2, r2, r.x2)):
        sel = k == kind
        out[sel] = _scaled(ratio[sel] * factor[sel], x[sel])
    sel = k == CATEGORY
    power = p[sel, INDEX["category_power"]]
    out[sel] = _scaled(np.sign(r1[sel]) * np.abs(r1[sel]) ** power, r.x1[sel])
    return _clipped(out, r)


def _rule2(out: Floats, sel: NDArray[np.bool_], r: Rows, factors: tuple[Floats, ...],
           length_factor: Floats) -> None:
    """Rule 2 into ``out[sel]``: centres weighted, lengths scaled by |r_i| and the factor."""
    r1, r2, w1, w2 = (f[sel] for f in factors)
    x1, x2 = r.x1[sel], r.x2[sel]
    s = w1 * np.abs(r1) * (x1[:, 1] - x1[:, 0]) * length_factor[sel] \
        + w2 * np.abs(r2) * (x2[:, 1] - x2[:, 0]) * length_factor[sel]
    c = w1 * (x1[:, 0] + x1[:, 1]) / 2.0 + w2 * (x2[:, 0] + x2[:, 1]) / 2.0
    out[sel] = np.stack([c - s / 2.0, c + s / 2.0], axis=1)


def _clipped(out: Floats, r: Rows) -> Floats:
    bound = r.bound[:, None]
    out = np.clip(out, -bound, bound)
    uni = r.unidirectional
    out[uni] = np.maximum(out[uni], 0.0)
    return np.nan_to_num(out, nan=0.0, posinf=0.0, neginf=0.0)


#: The rules whose trace entries hold the rules' inputs (a correction's holds the range before).
RULES = (RULE2_NAME, RULE3_NAME, RULE4_NAME, SAME_CATEGORY_NAME)


def _input(raw: Any, fap: int) -> Range | None:
    if raw is None:
        return None
    if isinstance(raw, list) and len(raw) == 2 and all(type(v) is int for v in raw) \
            and raw[0] <= raw[1]:
        return (raw[0], raw[1])
    raise ValueError(f"its trace of FAP {fap} holds an input {raw!r:.40}, not a range")


def trace_inputs(raw: Any) -> dict[int, tuple[Range | None, Range | None]]:
    """The rules' inputs per FAP from a stored trace (its JSON form, keyed ``"3"``): the
    archetype ranges each FAP was made from. Only what the fit reads is read, and its shape
    checked; a :class:`ValueError` says what is wrong."""
    if not isinstance(raw, Mapping):
        raise ValueError("its trace is not an object")
    out: dict[int, tuple[Range | None, Range | None]] = {}
    for key, entry in raw.items():
        if not (isinstance(key, str) and key.isdigit() and int(key) in BOUNDS):
            raise ValueError(f"its trace names {key!r:.20}, not a FAP")
        if not isinstance(entry, Mapping) or entry.get("rule") not in RULES:
            continue
        fap, inputs = int(key), entry.get("inputs")
        if not isinstance(inputs, list) or len(inputs) != 2:
            raise ValueError(f"its trace of FAP {fap} has no inputs")
        pair = (_input(inputs[0], fap), _input(inputs[1], fap))
        if pair != (None, None):
            out[fap] = pair
    return out


def geometry(context: Mapping[str, Any], rule_set: RuleSet
             ) -> tuple[tuple[str, ...], float, tuple[float, ...], float | None]:
    """(pair, a_I, the archetypes' activations, t) of a request from its context, or a
    :class:`ValueError` saying why the fit cannot use it. ``rule_set``: the set that made it,
    whose activation scale recovers the archetypes' activations from the ratios when the
    context does not record them (requests made before rule sets)."""
    if rule_set.angle != "atan2":
        raise ValueError("it was made with the literal angle tan^-1(a/e), whose t is not the "
                         "fitted rules' (atan2)")
    a_i = _real(context.get("activation"), "activation")
    if context.get("mode") == "same category":
        recorded = context.get("anchor_activation")
        anchor = _anchor(a_i, context.get("r"), recorded, rule_set)
        return (str(context["category"]),), a_i, (anchor,), None
    if context.get("mode") != "pair":
        raise ValueError("its context names no mode (pair or same category)")
    pair = context.get("pair")
    if not isinstance(pair, list) or len(pair) != 2:
        raise ValueError("its context names no pair")
    anchors = tuple(_anchor(a_i, context.get(f"r{k}"), context.get(f"activation{k}"), rule_set)
                    for k in (1, 2))
    return (str(pair[0]), str(pair[1])), a_i, anchors, _real(context.get("t"), "t")


def _real(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
        raise ValueError(f"its context has no {what}")
    return float(value)


def _anchor(a_i: float, r: Any, recorded: Any, rule_set: RuleSet) -> float:
    """An archetype's activation: recorded, or from the ratio r = act(a_I) / act(a_A)."""
    if recorded is not None:
        return _real(recorded, "archetype activation")
    if rule_set.magnitude:
        raise ValueError("it was made with activation magnitudes, from which the archetypes' "
                         "activations cannot be recovered")
    shift = rule_set.params.activation_shift  # a set with overrides records the activations
    return (a_i + shift) / _real(r, "activation ratio") - shift


def vector(params: Params) -> Floats:
    """A parameter vector in :data:`~.ruleset.NAMES` order."""
    return np.asarray(params.values(), dtype=np.float64)
