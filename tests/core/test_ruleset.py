"""Rule sets: the rules' numbers as named parameters (hand-computed expectations in comments),
the two built-in sets, files and how a request records a set."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fapreview.core import rules
from fapreview.core.datafile import dumps
from fapreview.core.errors import FapreviewError, RuleError
from fapreview.core.generate import Options, Request, generate
from fapreview.core.jsonio import request_from_dict, result_from_dict, result_to_dict
from fapreview.core.ruleset import (DEFAULT, LITERAL, NAMES, Params, RuleSet, RuleSetError,
                                    as_options, from_options, load_rule_set, parse_rule_set)
from fapreview.core.stored import read_request

#: A set with every continuous parameter away from its default.
PANEL = RuleSet("panel", Params(weight_start=0.2, weight_end=0.6, activation_shift=6.0,
                                length_factor=0.5, rule4_factor=0.3, category_power=2.0),
                provenance={"source": "a test"})
#: t of depressed (-0.3, -2.5) between afraid (145.008 deg) and sad (229.635 deg).
T_DEPRESSED = 0.49434051231322507


def _first(term: str, options: Options, lexicon, library):
    result = generate(Request(term, options=options), lexicon, library)
    return result, result.candidates[0]


def test_built_in_sets_are_the_options_they_always_were():
    assert from_options("proximity", "shifted", "atan2", 1.0) is DEFAULT
    assert from_options("as-printed", "signed", "atan", 1 / 3) is LITERAL
    assert Options().rule_set is DEFAULT and Options.literal().rule_set is LITERAL
    # a set given as such is recorded as the options that mean it: one request for one set
    assert Options(rules=DEFAULT) == Options()
    assert Options(rules=LITERAL, samples=2) == Options.literal(samples=2)
    assert "rules" not in Options(rules=DEFAULT).as_dict()
    other = from_options("as-printed", "magnitude", "atan2", 0.5)
    assert other.name == "options" and as_options(other) == {
        "weights": "as-printed", "activation": "magnitude", "angle": "atan2", "length_factor": 0.5}
    assert as_options(PANEL) is None


def test_rule2_and_rule4_with_named_parameters_by_hand(lexicon, library):
    result, cand = _first("depressed", Options(rules=PANEL, samples=0), lexicon, library)
    # w2 = 0.2 + (0.6 - 0.2) * t, w1 = 0.8 + (0.2 - 0.6) * t
    w2, w1 = 0.2 + 0.4 * T_DEPRESSED, 0.8 - 0.4 * T_DEPRESSED
    assert result.context["w1"] == pytest.approx(w1) and result.context["w2"] == pytest.approx(w2)
    # act(a) = a + 6: r1 = (-0.3 + 6) / (1.4 + 6) = 5.7 / 7.4, r2 = 5.7 / (-2.0 + 6) = 1.425
    r1, r2 = 5.7 / 7.4, 1.425
    assert result.context["r1"] == pytest.approx(r1) and result.context["r2"] == pytest.approx(r2)
    # F19: fear [-630, -570] (c -600, length 60), sadness [-265, -41] (c -153, length 224)
    # s = 0.5 * (w1 * r1 * 60 + w2 * r2 * 224) = 77.40; c = w1 * -600 + w2 * -153 = -422.21
    s = 0.5 * (w1 * r1 * 60 + w2 * r2 * 224)
    c = w1 * -600 + w2 * -153
    assert (round(c - s / 2), round(c + s / 2)) == (-461, -384)
    assert cand.faps[19] == (-461, -384)
    # F3, fear only: 0.3 * r1 * [400, 560] = [92.43, 129.41] -> [92, 129]
    assert cand.faps[3] == (92, 129)
    entry = cand.trace[3]
    assert entry.rule == rules.RULE4
    assert dict(entry.params) == {"activation_shift": 6.0, "rule4_factor": 0.3}
    assert set(cand.trace[19].params) == {"weight_start", "weight_end", "activation_shift",
                                          "length_factor"}
    assert cand.profile.provenance["rules"] == {"name": "panel", "digest": PANEL.digest}
    assert result.context["rules"]["name"] == "panel"


def test_same_category_power_by_hand(lexicon, library):
    # terrified (2.8) from afraid (1.4): r = 8.8 / 7.4 = 1.18919; r^2 = 1.41417
    # fear P(0) F3 [400, 560] -> [565.67, 791.93] -> [566, 792]
    result, cand = _first("terrified", Options(rules=PANEL, samples=0), lexicon, library)
    assert result.context["r"] == pytest.approx(8.8 / 7.4)
    assert cand.faps[3] == (566, 792)
    assert dict(cand.trace[3].params) == {"activation_shift": 6.0, "category_power": 2.0}


def test_an_override_serves_its_pair_both_ways_round(lexicon, library):
    own = RuleSet("pairs", pairs={"fear+sadness": {"weight_start": 0.9, "weight_end": 0.9,
                                                   "rule4_factor": 0.25}},
                  provenance={"source": "a test"})
    params, key = own.params_for(("fear", "sadness"))
    assert key == "fear+sadness" and params.weights(0.3) == pytest.approx((0.1, 0.9))
    # the other way round sadness is first: its weight is w1, still 0.9 everywhere
    params, key = own.params_for(("sadness", "fear"))
    assert key == "fear+sadness" and params.weights(0.3) == pytest.approx((0.9, 0.1))
    assert params.rule4_factor == 0.25
    assert own.params_for(("anger", "disgust")) == (own.params, None)
    result = generate(Request("depressed", options=Options(rules=own, samples=0)), lexicon, library)
    assert result.context["rules"]["override"] == "fear+sadness"
    assert result.context["w2"] == pytest.approx(0.9)


def test_a_set_round_trips_through_its_file(tmp_path: Path):
    path = tmp_path / "panel.json"
    path.write_text(PANEL.text(), "utf-8")
    back = load_rule_set(str(path))
    assert back == PANEL and back.digest == PANEL.digest
    assert back.provenance["source"] == "a test"
    assert load_rule_set("literal") is LITERAL


def test_the_digest_is_what_makes_candidates():
    renamed = RuleSet("another-name", PANEL.params, provenance={"source": "elsewhere"})
    assert renamed.digest == PANEL.digest  # name and provenance make no candidate
    assert RuleSet("panel", Params(rule4_factor=0.31)).digest != PANEL.digest


@pytest.mark.parametrize(("change", "said"), [
    ({"version": 2}, "version 2"),
    ({"parameters": {"rule4_factr": 0.5}}, "'rule4_factr' is not a parameter"),
    ({"parameters": {"length_factor": 0}}, "length_factor must be a number more than 0"),
    ({"parameters": {"weight_start": 1.5}}, "weight_start must be a number from 0 to 1"),
    ({"parameters": {"activation_shift": "4"}}, "activation_shift must be a number"),
    ({"provenance": {}}, "must record its provenance"),
    ({"name": "two words"}, "a rule set's name is"),
    ({"angle": "tan"}, "angle must be one of atan2, atan"),
    ({"pairs": {"fear+sadness": {"weight": 1}}}, "'weight' is not a parameter"),
    ({"pairs": {"a+b+c": {}}}, "a key names a pair"),
    ({"paramters": {}}, "'paramters' is not part of a rule set"),
])
def test_a_malformed_file_is_refused_in_one_line(change, said):
    raw = {**PANEL.to_dict(), **change}
    with pytest.raises(RuleSetError) as err:
        parse_rule_set(json.dumps(raw), "sets.json")
    assert said in str(err.value) and "\n" not in str(err.value)
    assert str(err.value).startswith("sets.json")


def test_json_that_is_not_usable_is_refused_as_every_data_file_is():
    with pytest.raises(RuleSetError, match="appears twice"):
        parse_rule_set('{"format": "fapreview-rules", "name": "a", "name": "b"}', "x.json")
    with pytest.raises(RuleSetError, match="not a rule set"):
        parse_rule_set('{"format": "fapreview-library"}', "x.json")


def test_an_unknown_name_says_what_there_is():
    with pytest.raises(RuleSetError, match="no rule set called 'panel'.*default, literal"):
        load_rule_set("panel")


def test_a_request_records_the_set_and_reads_back(lexicon, library):
    result = generate(Request("depressed", options=Options(rules=PANEL, samples=1)), lexicon,
                      library)
    data = json.loads(dumps(result_to_dict(result)))
    recorded = data["request"]["options"]["rules"]
    assert recorded["name"] == "panel" and recorded["digest"] == PANEL.digest
    assert set(recorded) == {"name", "digest", "parameters", "angle", "activation_magnitude",
                             "pairs"}
    back = result_from_dict(data)
    assert back.request == result.request
    assert [(c.faps, c.trace) for c in back.candidates] == \
        [(c.faps, c.trace) for c in result.candidates]
    stored, notes = read_request(data["request"], "request 1")
    assert stored.options.rule_set == PANEL and notes == ()
    # a set whose digest is not that of its parameters is refused
    recorded["parameters"]["rule4_factor"] = 0.35
    with pytest.raises(FapreviewError, match="digest"):
        request_from_dict(data["request"])


def test_a_set_and_the_rule_options_are_not_both_given():
    with pytest.raises(RuleError, match="either a rule set or the options"):
        Options(rules=PANEL, weights="as-printed")


def test_every_parameter_is_named_in_the_file():
    assert set(PANEL.to_dict()["parameters"]) == set(NAMES)


def test_a_name_that_ends_in_a_line_break_is_refused():
    with pytest.raises(RuleSetError, match="name"):
        RuleSet("panel\n")


ODD = (st.none() | st.booleans() | st.integers(-10**30, 10**30) | st.floats()
       | st.text(max_size=5) | st.lists(st.integers(), max_size=2)
       | st.dictionaries(st.sampled_from(list(NAMES) + ["x"]), st.floats() | st.text(max_size=2),
                         max_size=2))


@settings(max_examples=150)
@given(st.sampled_from(["name", "version", "parameters", "angle", "activation_magnitude",
                        "pairs", "provenance", "format", "weight_start", "extra"]), ODD)
def test_any_mutated_file_is_read_or_refused_in_one_line(key, value):
    raw = PANEL.to_dict()
    if key in NAMES:
        raw["parameters"] = {**raw["parameters"], key: value}
    else:
        raw[key] = value
    try:
        found = parse_rule_set(json.dumps(raw), "mutated.json")
    except RuleSetError as err:
        assert "\n" not in str(err) and str(err).startswith("mutated.json")
        return
    except ValueError:  # json.dumps of NaN or infinity writes what no JSON reader accepts
        return
    assert found.text() and parse_rule_set(found.text(), "again") == found
