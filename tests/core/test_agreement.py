"""Agreement statistics against published worked examples, to the printed decimals."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fapreview.core.agreement import (AgreementError, agreement_with_rest, bootstrap, confusion,
                                      estimate, fleiss_kappa, krippendorff_alpha, wilson_interval)

# Krippendorff (2011), "Computing Krippendorff's Alpha-Reliability", section C: 4 observers x 12
# units with missing values; printed alpha: nominal .743, ordinal .815, interval .849, ratio .797.
K = None
KRIPPENDORFF_2011 = [
    [1, 2, 3, 3, 2, 1, 4, 1, 2, K, K, K],
    [1, 2, 3, 3, 2, 2, 4, 1, 2, 5, K, 3],
    [K, 3, 3, 3, 2, 3, 4, 2, 2, 5, 1, K],
    [1, 2, 3, 3, 2, 4, 4, 1, 2, 5, 1, K],
]


@pytest.mark.parametrize("level, printed", [("nominal", 0.743), ("ordinal", 0.815),
                                            ("interval", 0.849), ("ratio", 0.797)])
def test_krippendorff_2011_worked_example(level, printed):
    assert round(krippendorff_alpha(KRIPPENDORFF_2011, level), 3) == printed


def test_nominal_alpha_does_not_depend_on_the_label_names():
    named = [[None if c is None else "abcde"[c - 1] for c in row] for row in KRIPPENDORFF_2011]
    assert round(krippendorff_alpha(named, "nominal"), 3) == 0.743


# The worked example of Fleiss' kappa in Wikipedia's article (10 subjects, 14 raters, 5
# categories; printed: P-bar 0.378, P-e 0.213, kappa 0.210), given here as counts per subject.
FLEISS_COUNTS = [[0, 0, 0, 0, 14], [0, 2, 6, 4, 2], [0, 0, 3, 5, 6], [0, 3, 9, 2, 0], [2, 2, 8, 1, 1],
                 [7, 7, 0, 0, 0], [3, 2, 6, 3, 0], [2, 5, 3, 2, 2], [6, 5, 2, 1, 0], [0, 2, 2, 3, 7]]


def _raters_by_units(counts):
    """14 raters x 10 units with the counts above (which rater said what does not matter)."""
    units = [[c for c, n in enumerate(row) for _ in range(n)] for row in counts]
    return [[units[u][r] for u in range(len(units))] for r in range(14)]


def test_fleiss_kappa_worked_example():
    assert round(fleiss_kappa(_raters_by_units(FLEISS_COUNTS)), 3) == 0.210


def test_fleiss_kappa_leaves_out_a_unit_a_rater_missed():
    """Three raters, four faces; the third rater missed face 4, which kappa (equal raters per
    unit) leaves out. By hand over faces 1-3, counted (a, b): (3, 0), (2, 1), (0, 3):
    P_i = 1, 1/3, 1, so P = 7/9; p_a = 5/9, p_b = 4/9, so P_e = 41/81;
    kappa = (7/9 - 41/81) / (1 - 41/81) = (22/81) / (40/81) = 11/20."""
    table: list[list[str | None]] = [["a", "a", "b", "a"],
                                     ["a", "a", "b", "b"],
                                     ["a", "b", "b", None]]
    assert fleiss_kappa(table) == pytest.approx(11 / 20)
    assert fleiss_kappa([row[:3] for row in table]) == pytest.approx(11 / 20)


# Newcombe (1998), "Two-sided confidence intervals for the single proportion", Table I: Wilson's
# score interval (no continuity correction), printed to 4 decimals.
@pytest.mark.parametrize("k, n, printed", [(81, 263, (0.2553, 0.3662)), (15, 148, (0.0624, 0.1605)),
                                           (0, 20, (0.0, 0.1611)), (1, 29, (0.0061, 0.1718))])
def test_wilson_interval_newcombe_1998(k, n, printed):
    assert tuple(round(x, 4) for x in wilson_interval(k, n)) == printed


@pytest.mark.parametrize("k, n", [(3, 2), (-1, 5), (0, 0)])
def test_impossible_proportions_are_refused(k, n):
    with pytest.raises(AgreementError):
        wilson_interval(k, n)


def test_perfect_and_undefined_agreement():
    same = [["joy", "fear", "joy"], ["joy", "fear", "joy"]]
    assert krippendorff_alpha(same) == 1.0 and fleiss_kappa(same) == 1.0
    with pytest.raises(AgreementError):
        krippendorff_alpha([["joy", None], [None, "fear"]])  # no unit seen twice
    with pytest.raises(AgreementError):
        fleiss_kappa([["joy"]])


def test_agreement_with_the_rest_by_hand():
    table: list[list[str | None]] = [["a", "a", "b", "a"],
                                     ["a", "b", "b", None],
                                     ["a", "a", "c", "a"]]
    # rater 0: unit 0 with a,a yes; 1 others b,a tie -> out; 2 others b,c tie -> out; 3 with a yes
    # rater 1: unit 0 yes; 1 others a,a -> b no; 2 others b,c tie -> out
    # rater 2: unit 0 yes; 1 others a,b tie -> out; 2 others b,b -> c no; 3 others a -> yes
    assert agreement_with_rest(table) == [1.0, 0.5, 2 / 3]


def test_confusion_counts_intended_against_chosen():
    m = confusion([("joy", "joy"), ("joy", "fear"), ("fear", "fear")], ["joy", "fear"],
                  ["joy", "fear", "none"])
    assert m.tolist() == [[1, 1, 0], [0, 1, 0]]


def test_bootstrap_interval_holds_the_estimate_and_is_seeded():
    est = estimate(krippendorff_alpha, KRIPPENDORFF_2011, reps=300, seed=1)
    assert est.low is not None and est.high is not None
    assert est.low <= est.value <= est.high and est.units == 11
    assert bootstrap(krippendorff_alpha, KRIPPENDORFF_2011, 300, 1) == (est.low, est.high)


@given(st.lists(st.lists(st.sampled_from(["joy", "fear", "none"]), min_size=6, max_size=6),
                min_size=2, max_size=5))
def test_coefficients_stay_in_their_ranges(table):
    assert krippendorff_alpha(table) <= 1.0  # no lower bound: systematic disagreement
    assert -1.0 <= fleiss_kappa(table) <= 1.0
    assert all(a is None or 0.0 <= a <= 1.0 for a in agreement_with_rest(table))
