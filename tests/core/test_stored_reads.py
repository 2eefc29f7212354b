"""The core's trusted reads of stored data (``fapreview.core.stored``): what today's checks accept
reads as before, with no note; what only today's bounds refuse reads as stored, with today's
refusal as its note; what has the wrong shape is still refused."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fapreview.core.errors import FapreviewError
from fapreview.core.faps import UNIDIRECTIONAL
from fapreview.core.generate import Options, Request
from fapreview.core.jsonio import request_from_dict
from fapreview.core.stored import OUTSIDE, read_profile, read_request, read_values
from fapreview.core.values import BOUNDS

finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e12, max_value=1e12)


@given(a=st.floats(-3.5, 3.5), e=st.floats(-3.5, 3.5), lf=st.floats(0.01, 10.0),
       samples=st.integers(0, 1000))
def test_what_today_accepts_reads_the_same_without_a_note(a, e, lf, samples) -> None:
    raw = Request(None, a, e, None, Options(length_factor=lf, samples=samples)).as_dict()
    request, notes = read_request(raw, "request 1")
    assert notes == () and request == request_from_dict(raw, "request 1")


@given(lf=finite, a=finite, e=finite, samples=st.integers(-10**6, 10**6),
       sigma=finite)
def test_a_stored_request_of_the_right_shape_always_reads(lf, a, e, samples, sigma) -> None:
    raw = {"term": None, "activation": a, "evaluation": e, "pair": None,
           "options": {"length_factor": lf, "samples": samples, "sigma_divisor": sigma}}
    request, notes = read_request(raw, "request 7")
    assert (request.activation, request.evaluation) == (a, e)
    assert (request.options.length_factor, request.options.samples,
            request.options.sigma_divisor) == (lf, samples, sigma)
    today_ok = True
    try:
        request_from_dict(raw, "request 7")
    except FapreviewError:
        today_ok = False
    assert bool(notes) != today_ok
    assert all(n.startswith(f"request 7 is {OUTSIDE}: ") for n in notes)
    assert request.as_dict() == {**raw, "options": {**Options().as_dict(), **raw["options"]}}


def test_a_length_factor_of_twenty_reads_with_todays_refusal_as_a_note() -> None:
    request, notes = read_request({"term": "depressed", "options": {"length_factor": 20}}, "request 1")
    assert request.options.length_factor == 20 and request.label.text == "depressed"
    assert notes == (f"request 1 is {OUTSIDE}: the length factor must be a number more than 0 "
                     "and at most 10, got 20",)


@pytest.mark.parametrize("raw, message", [
    ({"term": None, "activation": "x", "evaluation": 1}, "activation is 'x', not a number"),
    ({"term": None, "activation": math.inf, "evaluation": 1}, "not a finite number"),
    ({"term": "w", "activation": 1, "evaluation": 1}, "either a word or a point"),
    ({"term": "w", "options": {"weights": "loud"}}, "weights is 'loud', not one of"),
    ({"term": "w", "options": {"colour": 1}}, "which no fapreview wrote"),
    ({"term": "w", "pair": ["fear", "fear"]}, "two different emotions"),
])
def test_the_wrong_shape_is_still_refused(raw, message) -> None:
    with pytest.raises(FapreviewError, match="request 3: the request is malformed") as err:
        read_request(raw, "request 3")
    assert message in str(err.value)


@given(fap=st.sampled_from(sorted(BOUNDS)), lo=st.integers(-10**7, 10**7),
       width=st.integers(0, 10**7))
def test_stored_ranges_read_as_stored_noted_beyond_the_bound(fap, lo, width) -> None:
    hi = lo + width
    profile, notes = read_profile("p", {str(fap): [lo, hi]}, {"source": "s"}, "candidate 9")
    assert dict(profile.faps) == {fap: (lo, hi)} and profile.provenance == {"source": "s"}
    beyond = not (-BOUNDS[fap] <= lo and hi <= BOUNDS[fap])
    backwards = fap in UNIDIRECTIONAL and lo < 0
    assert bool(notes) == (beyond or backwards)
    assert all(n.startswith(f"candidate 9 is {OUTSIDE}: FAP {fap}") for n in notes)


@pytest.mark.parametrize("faps", [{"3": [5, 1]}, {"2": [0, 1]}, {"3": "wide"}, {"3": [0.5, 1]}])
def test_a_stored_profile_of_the_wrong_shape_is_refused(faps) -> None:
    with pytest.raises(FapreviewError):
        read_profile("p", faps, {}, "candidate 1")


def test_stored_values_beyond_the_bound_read_with_a_note() -> None:
    values, notes = read_values({"3": 9000, "19": -20}, "sample 4/1")
    assert dict(values) == {3: 9000, 19: -20}
    assert notes == (f"sample 4/1 is {OUTSIDE}: FAP 3 (open_jaw) = 9000 is more than 8 times its "
                     "practical range (0..1080): beyond fapreview's bound for it, +-8640",)
    assert read_values({"3": 100}, "s") == ({3: 100}, ())
    with pytest.raises(FapreviewError):
        read_values({"3": "a lot"}, "s")


@pytest.mark.parametrize("span", [[None, 1.5], [0.5, None]])
def test_a_trace_whose_raw_bound_is_null_is_refused_as_such(span) -> None:
    """A raw range is two finite numbers: a null bound says so (not a TypeError from float())."""
    from fapreview.core.jsonio import trace_from_dict

    entry = {"rule": "rule 4", "inputs": [[1, 2], None], "r1": 0.5, "raw": span, "result": [1, 2]}
    with pytest.raises(ValueError, match="raw is null, not a finite number"):
        trace_from_dict({"3": entry})
