"""Depressed from fear and sadness against the paper's Table 2 (docs/method.md 3.4)."""

from fapreview.core.generate import Options, Request, generate
from fapreview.core.profile import centre
from fapreview.core.reproduce import DEPRESSED, table2_report
from fapreview.core import rules


def _candidate(lexicon, library, options=None):
    result = generate(Request(term="depressed", options=options or Options()), lexicon, library)
    assert result.context["pair"] == ["fear", "sadness"]
    return next(c for c in result.candidates if c.profiles == (0, 0))


def test_depressed_has_exactly_table2s_faps_and_signs(lexicon, library):
    cand = _candidate(lexicon, library)
    assert set(cand.faps) == set(DEPRESSED)
    for fap, rng in cand.faps.items():
        assert (centre(rng) > 0) == (centre(DEPRESSED[fap]) > 0), fap


def test_depressed_rules_are_those_method_predicts(lexicon, library):
    cand = _candidate(lexicon, library)
    by_rule: dict[str, set[int]] = {}
    for fap, entry in cand.trace.items():
        by_rule.setdefault(entry.rule, set()).add(fap)
    assert by_rule == {rules.RULE2: {19, 20, 21, 22, 31, 32},
                       rules.RULE4: {3, 5, 33, 34, 35, 36}}


def test_depressed_open_jaw_by_hand(lexicon, library):
    # Rule 4 on fear's open_jaw [400, 560]: r1 = (-0.3 + 4) / (1.4 + 4) = 3.7 / 5.4;
    # (r1 / 2) * [400, 560] = [137.04, 191.85] -> [137, 192]
    assert _candidate(lexicon, library).faps[3] == (137, 192)


def test_table2_report_lists_both_readings(lexicon, library):
    text, comps = table2_report(lexicon, library)
    assert [c.label for c in comps] == ["default", "literal"]
    assert comps[1].options.length_factor == 1 / 3
    # docs/method.md 3.4: no reading comes within 74 FAP units on average
    assert all(c.mean_abs_diff >= 74 for c in comps)
    assert "[160, 230]" in text and "mean absolute difference" in text
