"""A whole ``rules fit``: contradictory corrections set aside, one global solution, optionally one
per pair of archetypes (or one archetype's own category), the errors per profile and per FAP,
and the leave-one-request-out error against the default rules (docs/rules.md).

Pure: it takes :class:`~fapreview.core.fit_model.Example` objects, which the review store makes
from what its panel approved (:mod:`fapreview.review.rule_fit`), and returns a :class:`Fit`
holding the new :class:`~fapreview.core.ruleset.RuleSet` and what a report says of it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from . import rules
from .fit import WIDTH, Estimate, FitError, Solved, solve
from .fit_errors import Error, errors, key_of, pair_rows, pooled
from .fit_held_out import Full, held_out
from .fit_model import CATEGORY, ONLY1, ONLY2, Example, Floats, Rows, predict, rows, vector
from .fit_model import RULE2 as RULE2_ROW
from .fit_model import RULE3 as RULE3_ROW
from .profile import Range, centre
from .ruleset import DEFAULT, NAMES, Params, RuleSet

#: Two corrections of one face contradict when each moves a FAP's centre this far, opposite ways.
CONTRARY = 10.0
#: A pair's own value is kept when it moves at least this share of the span from the global one.
OWN = 0.01


@dataclass(frozen=True)
class Fit:
    """What a fit found: the set, each parameter's estimate (globally, and per pair when asked),
    the error per profile, per FAP and per request left out, the FAPs set aside as
    contradictory (why), and the examples it used."""

    rule_set: RuleSet
    estimates: tuple[Estimate, ...]
    pairs: Mapping[str, tuple[Estimate, ...]]
    per_profile: tuple[Error, ...]
    per_fap: tuple[Error, ...]
    held_out: tuple[Error, ...]
    contradictory: tuple[str, ...]
    examples: tuple[Example, ...]
    noise: float
    #: How each request left out was fitted without it (fit_held_out.REFITTED or STEPPED).
    held_out_by: str = ""

    @property
    def unconstrained(self) -> tuple[str, ...]:
        """The parameters the data do not fix on their own."""
        return tuple(e.name for e in self.estimates if not e.constrained)


def contradictions(examples: Sequence[Example], bases: Sequence[Mapping[int, Range]]
                   ) -> dict[tuple[int, int], str]:
    """(example index, FAP) -> why, for every FAP that two corrections of one face (the same
    pair, point and archetype ranges) move opposite ways by :data:`CONTRARY` or more; ``bases``
    are the rules' ranges each correction started from."""
    faces: dict[tuple[Any, ...], list[int]] = {}
    for i, ex in enumerate(examples):
        if ex.revision_id is not None:
            faces.setdefault((ex.pair, ex.a_i, ex.anchors, ex.t), []).append(i)
    out: dict[tuple[int, int], str] = {}
    for corrected in (group for group in faces.values() if len(group) > 1):
        moves: dict[tuple[int, Any], list[tuple[int, float]]] = {}
        for i in corrected:
            for fap, inputs in examples[i].inputs.items():
                moved = centre(examples[i].target.get(fap, (0, 0))) - \
                    centre(bases[i].get(fap, (0, 0)))
                moves.setdefault((fap, inputs), []).append((i, moved))
        for (fap, _), found in moves.items():
            up = [i for i, d in found if d >= CONTRARY]
            down = [i for i, d in found if d <= -CONTRARY]
            if up and down:
                why = (f"FAP {fap}: {', '.join(examples[i].key for i in up)} raise it, "
                       f"{', '.join(examples[i].key for i in down)} lower it")
                out.update({(i, fap): why for i in up + down})
    return out


def _per_pair(examples: Sequence[Example], global_theta: Floats,
              contrary: Mapping[tuple[int, int], str]) -> dict[str, Solved]:
    """Each pair's (or category's) own solution, from the global one, on its examples."""
    out = {}
    for key in sorted({key_of(ex.pair) for ex in examples}):
        r, _ = pair_rows(examples, key, contrary)
        if len(r):
            out[key] = solve(r, global_theta)
    return out


def _override(estimates: tuple[Estimate, ...], global_theta: Floats) -> dict[str, float]:
    return {e.name: e.value for i, e in enumerate(estimates)
            if e.constrained and abs(e.value - global_theta[i]) >= OWN * WIDTH[i]}


def fit_all(examples: Sequence[Example], bases: Sequence[Mapping[int, Range]], name: str,
            provenance: Mapping[str, Any], per_pair: bool = False,
            held_out_error: bool = True) -> Fit:
    """Fit a rule set named ``name`` to ``examples`` (``bases``: the rules' ranges each one's
    chain started from); ``provenance`` starts the set's own."""
    if not examples:
        raise FitError("there is nothing to fit: every parameter is unconstrained "
                       f"({', '.join(NAMES)})")
    contrary = contradictions(examples, bases)
    r = rows(examples)
    keep = np.array([(int(e), int(f)) not in contrary for e, f in zip(r.example, r.fap,
                                                                      strict=True)], dtype=bool)
    start = vector(DEFAULT.params)
    found = _blamed(solve(r.take(keep), start), r.kind[~keep])
    pairs = _per_pair(examples, found.theta, contrary) if per_pair else {}
    overrides = {k: _override(p.estimates, found.theta) for k, p in pairs.items()}
    rule_set = RuleSet(name, Params.from_values(found.theta),
                       pairs={k: v for k, v in overrides.items() if v},
                       provenance=dict(provenance))
    per_profile, per_fap = _report(examples, r, keep, rule_set)
    loro, how = held_out(examples, Full(r.take(keep), found, pairs, contrary), per_pair) \
        if held_out_error else ((), "")
    contradictory = tuple(sorted(set(contrary.values())))
    made = _with_provenance(rule_set, examples, found.estimates, (per_profile, loro, how),
                            contradictory)
    return Fit(made, found.estimates, {k: p.estimates for k, p in pairs.items()}, per_profile,
               per_fap, loro, contradictory, tuple(examples), found.noise, how)


_KINDS = {RULE2_ROW: rules.RULE2, RULE3_ROW: rules.RULE3, ONLY1: rules.RULE4, ONLY2: rules.RULE4,
          CATEGORY: rules.SAME_CATEGORY}


def _blamed(found: Solved, set_aside: np.ndarray) -> Solved:
    """``found`` with each unconstrained parameter that the rows set aside as contradictory
    would have informed (by the rules they are made by) saying so."""
    informed = {name for kind in set(set_aside.tolist()) for name in rules.USES[_KINDS[kind]]}
    estimates = tuple(replace(e, why="the only corrections that inform it contradict each other")
                      if e.status == "unconstrained" and e.name in informed else e
                      for e in found.estimates)
    return replace(found, estimates=estimates)


def _thetas(examples: Sequence[Example], rule_set: RuleSet) -> tuple[Floats, list[int]]:
    """The parameter vectors ``rule_set`` uses for the examples, and each one's."""
    vectors: list[tuple[float, ...]] = []
    groups = []
    for ex in examples:
        params = rule_set.params_for(ex.pair)[0].values()
        if params not in vectors:
            vectors.append(params)
        groups.append(vectors.index(params))
    return np.asarray(vectors, dtype=np.float64), groups


def _report(examples: Sequence[Example], r: Rows, keep: np.ndarray, rule_set: RuleSet
            ) -> tuple[tuple[Error, ...], tuple[Error, ...]]:
    """The errors per profile and per FAP under ``rule_set`` (its own parameters per pair)."""
    thetas, groups = _thetas(examples, rule_set)
    grouped = replace(r, group=np.asarray(groups, dtype=np.int64)[r.example]).take(keep)
    labels = [f"{ex.key} ({ex.label})" if ex.label else ex.key for ex in examples]
    per_profile = errors(grouped, thetas, labels, grouped.example)
    faps = sorted({int(f) for f in grouped.fap})
    per_fap = errors(grouped, thetas, [f"FAP {f}" for f in faps],
                     np.searchsorted(np.asarray(faps), grouped.fap))
    return per_profile, per_fap


def _with_provenance(rule_set: RuleSet, examples: Sequence[Example],
                     estimates: tuple[Estimate, ...],
                     report: tuple[tuple[Error, ...], tuple[Error, ...], str],
                     contradictory: tuple[str, ...]) -> RuleSet:
    """The fitted set with what it was fitted to, and how well, in its provenance."""
    per_profile, loro, how = report
    fit: dict[str, Any] = {
        "profiles": len(examples), "requests": len({ex.request_id for ex in examples}),
        "candidates": sorted(ex.candidate_id for ex in examples),
        "revisions": sorted(ex.revision_id for ex in examples if ex.revision_id is not None),
        "verdicts": sorted({v for ex in examples for v in ex.verdict_ids}),
        "unconstrained": {e.name: e.why for e in estimates if not e.constrained},
        "contradictory": list(contradictory),
    }
    for what, found in (("error", per_profile), ("held_out_error", loro)):
        total = pooled(found)
        if total is not None:
            fit[what] = {"fitted": round(total.fitted, 3), "default": round(total.default, 3),
                         "bounds": total.bounds}
    if how and "held_out_error" in fit:
        fit["held_out_error"]["how"] = how
    return replace(rule_set, provenance={**rule_set.provenance, "fit": fit})


@dataclass(frozen=True)
class Scored:
    """How near ``rule_set``'s candidates come to the approved profiles: the mean absolute bound
    difference per FAP and per profile (FAP units, weighted as the fit weighs profiles)."""

    rule_set: RuleSet
    per_fap: Mapping[int, float]
    per_profile: Mapping[str, float]
    overall: float


def score(examples: Sequence[Example], rule_set: RuleSet) -> Scored:
    """``rule_set`` against every example's approved ranges (``rules compare``)."""
    thetas, groups = _thetas(examples, rule_set)
    r = rows(examples, groups)
    diff = np.abs(predict(r, thetas, rule_set.magnitude) - r.target)
    w = r.weight[:, None] * np.ones((1, 2))

    def mean(keep: np.ndarray) -> float:
        return float((diff[keep] * w[keep]).sum() / w[keep].sum())

    faps = sorted({int(f) for f in r.fap})
    return Scored(rule_set, {f: mean(r.fap == f) for f in faps},
                  {ex.key: mean(r.example == i) for i, ex in enumerate(examples)
                   if (r.example == i).any()},
                  mean(np.ones(len(r), dtype=bool)) if len(r) else 0.0)
