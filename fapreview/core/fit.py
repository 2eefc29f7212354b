"""``rules fit``'s solver: the rule set whose candidates come nearest, bound by bound, to what
the panel approved (least squares with scipy's bounded trust-region solver), and what the data
can and cannot say about each parameter.

Every residual is a predicted bound minus the approved one, in FAP units, times the square root
of the profile's weight (how the panel approved it). A weak pull towards the starting values (a
Gaussian prior: moving a parameter by its :data:`SCALE` costs as much as a bound :data:`PRIOR`
FAP units off) makes the answer unique where the data leave a direction free, and keeps such a
direction at the defaults; the posterior spread of each parameter then says whether the data
constrain it (:func:`constraints`): a parameter no profile informs, or one the data fix only in
combination with another, is reported *unconstrained* instead of being given a number that means
nothing. :mod:`fapreview.core.fit_run` makes a whole fit of these steps.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares

from .errors import FapreviewError
from .fit_model import Floats, Rows, predict
from .ruleset import NAMES, PARAMETERS

#: The pull towards the starting values: moving a parameter by its scale costs as much as a bound
#: PRIOR FAP units off.
PRIOR = 2.0
#: Each parameter's scale: a move that changes candidates plainly (half the weight, the
#: default's own shift, half a length, a quarter of a factor, one power).
SCALE = np.array([{"weight_start": 0.5, "weight_end": 0.5, "activation_shift": 4.0,
                   "length_factor": 0.5, "rule4_factor": 0.25, "category_power": 1.0}[name]
                  for name in NAMES])
#: The least noise assumed per bound (FAP units): bounds are whole numbers, set by hand.
NOISE_FLOOR = 2.0
#: A parameter whose posterior spread is more than this share of its prior spread is one the
#: data do not fix (alone).
LOOSE = 0.5
#: Fitted values are written with this many significant digits.
DIGITS = 5
SPANS = np.array([p.fitted for p in PARAMETERS], dtype=np.float64)
LO, HI = SPANS[:, 0], SPANS[:, 1]
WIDTH = HI - LO


class FitError(FapreviewError, ValueError):
    """A fit that cannot be made (nothing approved): the message says what is unconstrained."""


@dataclass(frozen=True)
class Estimate:
    """One parameter: where the fit started, where it ended, its posterior spread (in its own
    units), and whether the data constrain it (``estimated``), only in combination with
    another (``combination``) or not at all (``unconstrained``), with why."""

    name: str
    start: float
    value: float
    spread: float
    status: str
    why: str = ""

    @property
    def moved(self) -> float:
        return self.value - self.start

    @property
    def constrained(self) -> bool:
        return self.status == "estimated"


@dataclass(frozen=True)
class Solved:
    """One least-squares solution: the parameters, each one's estimate, the data residuals'
    noise level; and, for :func:`left_out`, the data's Jacobian and residuals there (two rows
    per row of the data: its lower and its upper bound) and the whole objective's gradient and
    Gauss-Newton Hessian."""

    theta: Floats
    estimates: tuple[Estimate, ...]
    noise: float
    jac: Floats = field(default_factory=lambda: np.zeros((0, len(NAMES))))
    rest: Floats = field(default_factory=lambda: np.zeros(0))
    gradient: Floats = field(default_factory=lambda: np.zeros(len(NAMES)))
    hessian: Floats = field(default_factory=lambda: np.eye(len(NAMES)))


def left_out(found: Solved, rows: NDArray[np.bool_]) -> Floats:
    """The parameters ``found`` would have without the data ``rows``, by one Gauss-Newton step
    from it (exact for a model linear in its parameters; near a solution, close for the rules):
    the step that zeroes the gradient of what is left, kept inside the spans."""
    both = np.repeat(rows, 2)
    jac, rest = found.jac[both], found.rest[both]
    hessian = found.hessian - jac.T @ jac
    gradient = found.gradient - jac.T @ rest
    step = np.linalg.solve(hessian, gradient)
    out: Floats = np.clip(found.theta - step, LO, HI)
    return out


def _rounded(theta: Floats) -> Floats:
    """``theta`` as a set file writes it (:data:`DIGITS` significant digits), inside the spans."""
    out: Floats = np.clip(np.array([float(f"{v:.{DIGITS}g}") for v in theta]), LO, HI)
    return out


def solve(r: Rows, start: Floats, centre: Floats | None = None, magnitude: bool = False,
          iterations: int = 200) -> Solved:
    """Least squares of ``r``'s weighted bound residuals from ``start``, pulled towards
    ``centre`` (default: the start), inside each parameter's fitted span."""
    x0 = np.clip(start, LO, HI)
    prior = x0 if centre is None else np.clip(centre, LO, HI)
    if not len(r):  # nothing left to fit (every row contradicted another)
        return Solved(_rounded(prior), constraints(np.zeros((0, len(NAMES))), NOISE_FLOOR, prior,
                                                   _rounded(prior)), NOISE_FLOOR)
    weight = np.sqrt(r.weight)[:, None]

    def residuals(theta: Floats) -> Floats:
        data = ((predict(r, theta, magnitude) - r.target) * weight).ravel()
        return np.concatenate([data, PRIOR * (theta - prior) / SCALE])

    found = least_squares(residuals, x0, bounds=(LO, HI), method="trf", x_scale=WIDTH,
                          tr_solver="lsmr", max_nfev=iterations)
    theta = _rounded(found.x)
    data_rows = 2 * len(r)
    whole = np.asarray(found.jac)
    jac, everything = whole[:data_rows], residuals(theta)
    rest = everything[:data_rows]
    noise = max(float(np.sqrt(np.mean(rest ** 2))) if data_rows else 0.0, NOISE_FLOOR)
    return Solved(theta, constraints(jac, noise, prior, theta), noise, jac, rest,
                  whole.T @ everything, whole.T @ whole)


def constraints(jac: Floats, noise: float, start: Floats, theta: Floats) -> tuple[Estimate, ...]:
    """Each parameter's posterior spread from the data's Jacobian (the prior of :func:`solve`,
    the residuals' noise level) and what it says: a parameter whose column is (nearly) empty is
    informed by no profile; one whose spread the data narrow by less than :data:`LOOSE` although
    informed is fixed only in combination with the parameter it is most correlated with."""
    scaled = jac * SCALE / noise  # residuals in noise units, parameters in scale units
    prior = (PRIOR / noise) ** 2
    cov = np.linalg.inv(scaled.T @ scaled + prior * np.eye(len(NAMES)))
    spread = np.sqrt(np.diag(cov))
    corr = cov / np.outer(spread, spread)
    informed = np.sqrt((scaled ** 2).sum(axis=0))
    out = []
    for i, name in enumerate(NAMES):
        if informed[i] < 0.1:
            status, why = "unconstrained", "no approved profile depends on it"
        elif spread[i] > LOOSE / np.sqrt(prior):
            j = max((k for k in range(len(NAMES)) if k != i), key=lambda k: abs(corr[i, k]))
            status = "combination"
            why = f"fixed only together with {NAMES[j]} (correlation {corr[i, j]:+.2f})"
        else:
            status, why = "estimated", ""
        out.append(Estimate(name, float(start[i]), float(theta[i]), float(spread[i] * SCALE[i]),
                            status, why))
    return tuple(out)
