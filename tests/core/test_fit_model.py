"""The fit's vectorised rules compute what the generator computes: for any rule set and request,
its bounds are the trace's raw ranges (clipped as the rules clip them, (0, 0) where a FAP is
dropped); and a request's geometry reads back from its context, also for requests stored before
contexts recorded the archetypes' activations."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fapreview.core.errors import FapreviewError
from fapreview.core.faps import UNIDIRECTIONAL
from fapreview.core.fit_model import Example, geometry, predict, rows, vector
from fapreview.core.generate import Options, Request, generate
from fapreview.core.ruleset import DEFAULT, LITERAL, PARAMETERS, Params, RuleSet
from fapreview.core.values import BOUNDS


def _example(result, candidate, rule_set) -> Example:
    pair, a_i, anchors, t = geometry(result.context, rule_set)
    return Example("c", 1, 1, pair, a_i, anchors, t,
                   {f: e.inputs for f, e in candidate.trace.items()}, dict(candidate.faps))


def _expected(entry) -> tuple[float, float]:
    """What the rules made before rounding, clipped as rules.finish clips."""
    if entry.raw is None:
        return (0.0, 0.0)
    bound = BOUNDS[entry.fap]
    lo, hi = (min(max(x, -bound), bound) for x in entry.raw)
    if entry.fap in UNIDIRECTIONAL:
        lo, hi = max(lo, 0.0), max(hi, 0.0)
    return lo, hi


params = st.builds(Params, **{p.name: st.floats(*p.fitted) for p in PARAMETERS})
points = st.tuples(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0)).filter(
    lambda p: abs(p[0]) + abs(p[1]) > 0.3)


@settings(max_examples=60)
@given(params, points | st.sampled_from(["depressed", "suspicious", "guilty", "terrified",
                                          "worried"]))
def test_the_model_is_the_generator(lexicon, library, values, where):
    rule_set = RuleSet("any", values)
    options = Options(rules=rule_set, samples=0)
    request = Request(where, options=options) if isinstance(where, str) else \
        Request(None, where[0], where[1], options=options)
    try:
        result = generate(request, lexicon, library)
    except FapreviewError:  # the rules refuse the request (every candidate neutral, ...)
        return
    for candidate in result.candidates:
        ex = _example(result, candidate, options.rule_set)
        r = rows([ex])
        got = predict(r, vector(options.rule_set.params_for(ex.pair)[0]))
        want = np.array([_expected(candidate.trace[int(f)]) for f in r.fap])
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-6)


def test_an_old_request_s_geometry_comes_from_its_ratios():
    # schema 3's request 1 (depressed under the default rules) recorded no archetype
    # activations: r1 = (-0.3 + 4) / (1.4 + 4) -> a1 = 3.7 / r1 - 4 = 1.4; r2 = 1.85 -> -2.0
    context = {"activation": -0.3, "mode": "pair", "pair": ["fear", "sadness"],
               "r1": 0.6851851851851851, "r2": 1.85, "t": 0.49434051231322507}
    pair, a_i, anchors, t = geometry(context, DEFAULT)
    assert pair == ("fear", "sadness") and a_i == -0.3 and t == context["t"]
    assert anchors == pytest.approx((1.4, -2.0))
    # worried (same category as fear): r = 4.4 / 5.4 -> a = 1.4
    assert geometry({"activation": 0.4, "mode": "same category", "category": "fear",
                     "r": 0.8148148148148149}, DEFAULT)[2] == pytest.approx((1.4,))


def test_a_literal_request_is_not_read_with_another_angle():
    with pytest.raises(ValueError, match="literal angle"):
        geometry({"activation": 0.4, "mode": "pair"}, LITERAL)


def test_a_dropped_fap_is_compared_with_the_neutral_face(lexicon, library):
    result = generate(Request("depressed", options=Options(samples=0)), lexicon, library)
    cand = result.candidates[0]
    ex = _example(result, cand, DEFAULT)
    dropped = Example(ex.key, 1, 1, ex.pair, ex.a_i, ex.anchors, ex.t, ex.inputs,
                      {f: r for f, r in cand.faps.items() if f != 3})
    r = rows([dropped])
    assert r.target[list(r.fap).index(3)].tolist() == [0.0, 0.0]
    assert r.target[list(r.fap).index(19)].tolist() == list(cand.faps[19])
