"""The leave-one-request-out error of a fit: each request in turn fitted without it (its
global parameters, and with a fit per pair its pair's own too), scored on the request it did
not see, beside the default rules' score.

Up to :data:`EXACT` requests, each one left out is a refit (from the full fit's answer, pulled
towards the defaults as the full fit is). Beyond, a refit per request would cost more than the
fit itself many times over, so each is one Gauss-Newton step from the full fit, with the left-out
rows' share of the gradient and Hessian taken away (:func:`~fapreview.core.fit.left_out`): exact
for a model linear in its parameters, and close near a solution of the rules, whose bounds are
smooth in every parameter but where a rule 3 intersection empties or a clip begins.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .fit import Solved, left_out, solve
from .fit_errors import Error, errors, key_of, pair_rows
from .fit_model import Example, Floats, Rows, vector
from .ruleset import DEFAULT

#: Up to this many requests, each one left out is refitted; beyond, one Gauss-Newton step each.
EXACT = 40
#: The most solver steps of a refit (it starts from the full fit's answer).
STEPS = 40
REFITTED = "each refitted without it"
STEPPED = "each one Gauss-Newton step from the full fit without it"


@dataclass(frozen=True)
class Full:
    """What the full fit found, as the held-out fits start from it: its rows (less the
    contradictory ones), its global solution and, per pair, the pair's own."""

    rows: Rows
    solved: Solved
    pairs: Mapping[str, Solved]
    contrary: Mapping[tuple[int, int], str]


def held_out(examples: Sequence[Example], full: Full, per_pair: bool
             ) -> tuple[tuple[Error, ...], str]:
    """Each request's error when left out, and how each was fitted without it ('' when there
    are fewer than two requests: nothing to leave out)."""
    requests = sorted({ex.request_id for ex in examples})
    if len(requests) < 2:
        return (), ""
    exact = len(requests) <= EXACT
    r = full.rows
    of_row = np.asarray([examples[int(i)].request_id for i in r.example])
    default = vector(DEFAULT.params)
    out: list[Error] = []
    for request in requests:
        drop = of_row == request
        if not drop.any() or drop.all():
            continue
        theta = solve(r.take(~drop), full.solved.theta, default, iterations=STEPS).theta \
            if exact else left_out(full.solved, drop)
        test = r.take(drop)
        mine = [ex for ex in examples if ex.request_id == request]
        if per_pair:
            theta, test = _pair(examples, mine[0].pair, request, (theta, exact), full)
        label = f"request {request} ({mine[0].label})" if mine[0].label else f"request {request}"
        out += errors(test, theta, [label], np.zeros(len(test), dtype=np.int64))
    return tuple(out), REFITTED if exact else STEPPED


def _pair(examples: Sequence[Example], pair: tuple[str, ...], request: int,
          start: tuple[Floats, bool], full: Full) -> tuple[Floats, Rows]:
    """The left-out request's pair fitted without it (from ``start``'s global parameters, the
    global fit without it) and the request's rows in the pair's order."""
    theta, exact = start
    key = key_of(pair)
    r, mine = pair_rows(examples, key, full.contrary)
    of_row = np.asarray([examples[mine[int(i)]].request_id for i in r.example])
    drop = of_row == request
    if (~drop).any():
        if exact:
            theta = solve(r.take(~drop), theta, iterations=STEPS).theta
        elif key in full.pairs:
            theta = left_out(full.pairs[key], drop)
    return theta, r.take(drop)
