"""How far a fit's rules are from what the panel approved: the mean absolute bound difference
of groups of rows (a profile, a FAP, a request left out) against the default rules', and the
rows of one pair of archetypes, every example in the pair's own order."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from .fit_model import Example, Floats, Rows, predict, rows, vector
from .ruleset import DEFAULT, pair_key


@dataclass(frozen=True)
class Error:
    """A mean absolute bound difference (FAP units, weighted as the fit weighs profiles) under
    the fitted and the default rules, over ``bounds`` bounds."""

    label: str
    bounds: int
    fitted: float
    default: float
    #: The bounds' summed weight, by which errors are pooled.
    weight: float = 1.0


def pooled(errors: Sequence[Error]) -> Error | None:
    """``errors`` pooled bound by bound, as the fit weighs them (None when there are none)."""
    total = sum(e.weight for e in errors)
    if not errors or not total:
        return None
    return Error("all", sum(e.bounds for e in errors),
                 sum(e.fitted * e.weight for e in errors) / total,
                 sum(e.default * e.weight for e in errors) / total, total)


def errors(r: Rows, theta: Floats, labels: Sequence[str], by: NDArray[np.int64]
           ) -> tuple[Error, ...]:
    """The error of each group of rows (``by``: a label's index per row) under ``theta`` (a
    vector per group of :attr:`Rows.group`), against the default rules'."""
    fitted = predict(r, theta)
    base = predict(replace(r, group=np.zeros_like(r.group)), vector(DEFAULT.params))
    n = len(labels)
    weight = np.bincount(by, weights=2.0 * r.weight, minlength=n)
    count = np.bincount(by, minlength=n)
    sums = [np.bincount(by, weights=np.abs(p - r.target).sum(axis=1) * r.weight, minlength=n)
            for p in (fitted, base)]
    return tuple(Error(label, 2 * int(count[i]), float(sums[0][i] / weight[i]),
                       float(sums[1][i] / weight[i]), float(weight[i]))
                 for i, label in enumerate(labels) if count[i])


def key_of(pair: tuple[str, ...]) -> str:
    """The key of a pair's own parameters: its emotions in name order (one for a category)."""
    return pair_key(tuple(sorted(pair)))


def flipped(ex: Example) -> Example:
    """``ex`` in its pair's key order (a pair's own fit sees every example one way round)."""
    if ex.is_category or pair_key(ex.pair) == key_of(ex.pair):
        return ex
    inputs = {f: (x2, x1) for f, (x1, x2) in ex.inputs.items()}
    return replace(ex, pair=ex.pair[::-1], anchors=ex.anchors[::-1],
                   t=None if ex.t is None else 1.0 - ex.t, inputs=inputs)


def pair_rows(examples: Sequence[Example], key: str,
              contrary: Mapping[tuple[int, int], str]) -> tuple[Rows, list[int]]:
    """The rows of the examples of pair (or category) ``key``, each in the key's order, less
    the contradictory ones; and which examples they are (a row's ``example`` indexes this)."""
    mine = [i for i, ex in enumerate(examples) if key_of(ex.pair) == key]
    r = rows([flipped(examples[i]) for i in mine])
    keep = np.array([(mine[int(e)], int(f)) not in contrary
                     for e, f in zip(r.example, r.fap, strict=True)], dtype=bool)
    return r.take(keep), mine
