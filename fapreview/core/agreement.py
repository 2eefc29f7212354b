"""Agreement of a panel, as face-perception papers report it: recognition rates with Wilson
intervals, Fleiss' kappa and Krippendorff's alpha with bootstrap intervals, and each rater's
agreement with the rest.

The coefficients come from the libraries the field cites (statsmodels' ``fleiss_kappa``, the
``krippendorff`` package), so that a reported figure is the figure a reader's own tools give; this
module only shapes the data for them. Data are a table of raters x units: a code per cell, or None
where a rater did not judge a unit.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass
from statistics import NormalDist
from typing import Literal

import numpy as np

from .errors import FapreviewError

Level = Literal["nominal", "ordinal", "interval", "ratio"]
Table = Sequence[Sequence[Hashable | None]]  # raters x units


class AgreementError(FapreviewError, ValueError):
    """Data from which a coefficient cannot be computed; the message says what is missing."""


@dataclass(frozen=True)
class Estimate:
    """A coefficient with its 95 % bootstrap interval (None where resampling cannot give one) and
    how many units it rests on."""

    value: float
    low: float | None
    high: float | None
    units: int

    def as_dict(self) -> dict[str, float | int | list[float | None] | None]:
        return {"value": _finite(self.value), "ci95": [_finite(self.low), _finite(self.high)],
                "units": self.units}


def _finite(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else round(float(x), 6)


def wilson_interval(successes: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson's score interval for a proportion: sound for the small panels and the rates near 0
    or 1 of recognition studies, where the normal approximation leaves [0, 1]."""
    if n <= 0:
        raise AgreementError("a rate needs at least one judgement")
    if not 0 <= successes <= n:
        raise AgreementError(f"{successes} successes out of {n} is impossible")
    z = NormalDist().inv_cdf(0.5 + confidence / 2)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def _number(cell: Hashable) -> float:
    assert isinstance(cell, (int, float))
    return float(cell)


def _codes(table: Table, order: Sequence[Hashable] | None = None) -> np.ndarray:
    """Raters x units as floats (NaN: not judged): labels become their index in ``order`` (or in
    sorted order), numbers stay numbers."""
    cells = [c for row in table for c in row if c is not None]
    if order is None and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in cells):
        return np.array([[np.nan if c is None else _number(c) for c in row] for row in table], float)
    index = {c: i for i, c in enumerate(order if order is not None else sorted(set(cells), key=str))}
    return np.array([[np.nan if c is None else float(index[c]) for c in row] for row in table], float)


def _pairable(codes: np.ndarray) -> np.ndarray:
    """Units judged by at least two raters: the only ones that carry agreement."""
    return np.nonzero((~np.isnan(codes)).sum(0) >= 2)[0]


def krippendorff_alpha(table: Table, level: Level = "nominal",
                       order: Sequence[Hashable] | None = None) -> float:
    """Krippendorff's alpha over raters x units; missing judgements allowed. ``order`` ranks the
    labels for an ordinal level (ratings 1-7 are ordered by their numbers already)."""
    import krippendorff

    codes = _codes(table, order)
    units = _pairable(codes)
    if len(units) == 0:
        raise AgreementError("Krippendorff's alpha needs a unit judged by at least two raters")
    if len(np.unique(codes[:, units][~np.isnan(codes[:, units])])) < 2:
        return 1.0  # every judgement the same: perfect agreement, though alpha's formula is 0/0
    return float(krippendorff.alpha(reliability_data=codes[:, units], level_of_measurement=level))


def fleiss_kappa(table: Table) -> float:
    """Fleiss' kappa over the units that every rater judged (it assumes as many raters per unit)."""
    from statsmodels.stats.inter_rater import fleiss_kappa as statsmodels_fleiss

    codes = _codes(table)
    complete = np.nonzero((~np.isnan(codes)).all(0))[0]
    if len(table) < 2 or len(complete) == 0:
        raise AgreementError("Fleiss' kappa needs two or more raters and a unit all of them judged")
    labels = sorted({c for c in codes[:, complete].ravel()})
    counts = np.array([[np.sum(codes[:, u] == c) for c in labels] for u in complete])
    if len(labels) == 1:
        return 1.0
    return float(statsmodels_fleiss(counts, method="fleiss"))


def bootstrap(statistic: Callable[[Table], float], table: Table, reps: int = 1000,
              seed: int = 0) -> tuple[float | None, float | None]:
    """Percentile 95 % interval of ``statistic`` over units resampled with replacement (the
    raters stay); resamples where the statistic is undefined are left out."""
    if not table or not table[0]:
        return None, None
    rng = np.random.default_rng(seed)
    n = len(table[0])
    values = []
    for _ in range(reps):
        pick = rng.integers(0, n, n)
        try:
            v = statistic([[row[i] for i in pick] for row in table])
        except AgreementError:
            continue
        if math.isfinite(v):
            values.append(v)
    if len(values) < reps // 2:
        return None, None
    low, high = np.percentile(values, [2.5, 97.5])
    return float(low), float(high)


def estimate(statistic: Callable[[Table], float], table: Table, reps: int = 1000,
             seed: int = 0) -> Estimate:
    """A coefficient and its bootstrap interval."""
    value = statistic(table)
    low, high = bootstrap(statistic, table, reps, seed)
    return Estimate(value, low, high, len(_pairable(_codes(table))))


def agreement_with_rest(table: Table) -> list[float | None]:
    """Per rater: the share of units they judged on which they chose what most of the other raters
    chose (units where the others tie or nobody else judged are left out; None if none is left)."""
    out: list[float | None] = []
    for r, row in enumerate(table):
        agree = total = 0
        for u, mine in enumerate(row):
            if mine is None:
                continue
            others = Counter(table[o][u] for o in range(len(table)) if o != r and table[o][u] is not None)
            ranked = others.most_common(2)
            if not ranked or (len(ranked) == 2 and ranked[0][1] == ranked[1][1]):
                continue
            total += 1
            agree += ranked[0][0] == mine
        out.append(agree / total if total else None)
    return out


def confusion(pairs: Sequence[tuple[Hashable, Hashable]], rows: Sequence[Hashable],
              columns: Sequence[Hashable]) -> np.ndarray:
    """Counts of (intended, chosen) pairs, rows x columns in the given orders."""
    r = {k: i for i, k in enumerate(rows)}
    c = {k: i for i, k in enumerate(columns)}
    out = np.zeros((len(rows), len(columns)), int)
    for intended, chosen in pairs:
        out[r[intended], c[chosen]] += 1
    return out

