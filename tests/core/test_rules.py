"""Each rule on small hand-computed profiles (expected values worked out by hand in comments)."""

import math

import pytest

from fapreview.core import rules, wheel
from fapreview.core.errors import RuleError
from fapreview.core.generate import Options, Request, generate, request_label
from fapreview.core.profile import Profile, centre_value, round_half_away
from fapreview.core.rules import Factors


def prof(name, faps):
    return Profile.create(name, faps)


def test_round_half_away_from_zero():
    assert [round_half_away(x) for x in (0.5, 1.5, 2.5, -0.5, -2.5, 2.49, -2.51)] == \
        [1, 2, 3, -1, -3, 2, -3]


def test_a_range_centre_is_rounded_half_away_from_zero():
    # (-151 + -110) / 2 = -130.5: -131 (half away from zero), not Python's round-half-to-even -130
    assert centre_value((-151, -110)) == -131
    assert [centre_value(r) for r in ((110, 151), (-150, -110), (0, 1), (-1, 0))] == [131, -130, 1, -1]


def test_a_request_is_called_one_way_for_people_and_one_way_in_names():
    assert request_label("depressed", None, None) == ("depressed", "depressed")
    assert request_label(None, -0.3, -2.5) == ("(-0.3, -2.5)", "ae_-0.3_-2.5")
    assert Request(None, 0.4, -2.1).label.token == "ae_0.4_-2.1"


def test_rule2_known_weights_and_ratios():
    # X1 = [100, 200]: c1 = 150, length 100; X2 = [300, 500]: c2 = 400, length 200.
    # r1 = 0.5, r2 = 2 -> s1 = 50, s2 = 400; w1 = 0.25, w2 = 0.75
    # s = 0.25*50 + 0.75*400 = 312.5; c = 0.25*150 + 0.75*400 = 337.5
    # X = [337.5 - 156.25, 337.5 + 156.25] = [181.25, 493.75] -> [181, 494]
    faps, trace = rules.merge(prof("a", {31: (100, 200)}), prof("b", {31: (300, 500)}),
                              Factors(0.5, 2.0, 0.25, 0.75))
    assert faps == {31: (181, 494)}
    t = trace[31]
    assert t.rule == rules.RULE2
    assert t.inputs == ((100, 200), (300, 500))
    assert t.r == (0.5, 2.0) and t.w == (0.25, 0.75)
    assert t.raw == pytest.approx((181.25, 493.75))


def test_rule2_length_factor_one_third():
    # Same as above with s_i = 1/3 |r_i| length: s1 = 50/3, s2 = 400/3, s = 0.25*50/3 + 0.75*400/3
    # = 104.1667; c = 337.5 -> [285.417, 389.583] -> [285, 390]
    faps, _ = rules.merge(prof("a", {31: (100, 200)}), prof("b", {31: (300, 500)}),
                          Factors(0.5, 2.0, 0.25, 0.75, length_factor=1 / 3))
    assert faps == {31: (285, 390)}


def test_rule3_empty_intersection_drops_the_fap():
    # [100, 200] (positive) against [-300, -100] (negative): r1 X1 = [50, 100], r2 X2 = [-300, -100]
    faps, trace = rules.merge(prof("a", {19: (100, 200)}), prof("b", {19: (-300, -100)}),
                              Factors(0.5, 1.0, 0.5, 0.5))
    assert 19 not in faps
    assert trace[19].rule == rules.RULE3 and trace[19].result is None
    assert "empty" in trace[19].notes[0]


def test_rule3_non_empty_intersection():
    # X1 = [-50, 150] centre 50 (positive), X2 = [-120, 40] centre -40 (negative).
    # r1 = 1 -> [-50, 150]; r2 = 0.5 -> [-60, 20]; intersection [-50, 20]
    faps, trace = rules.merge(prof("a", {4: (-50, 150)}), prof("b", {4: (-120, 40)}),
                              Factors(1.0, 0.5, 0.3, 0.7))
    assert faps == {4: (-50, 20)}
    assert trace[4].rule == rules.RULE3


def test_rule3_an_intersection_of_one_point_keeps_the_fap():
    # X1 = [-50, 150] centre 50 (positive), X2 = [-100, -50] centre -75 (negative); r1 = r2 = 1:
    # they meet in the one value -50, a range [-50, -50] (not an empty intersection)
    assert rules.rule3((-50.0, 150.0), (-100.0, -50.0), Factors(1.0, 1.0, 0.5, 0.5)) == (-50.0, -50.0)
    faps, trace = rules.merge(prof("a", {4: (-50, 150)}), prof("b", {4: (-100, -50)}),
                              Factors(1.0, 1.0, 0.5, 0.5))
    assert faps == {4: (-50, -50)}
    assert trace[4].rule == rules.RULE3 and trace[4].result == (-50, -50)


def test_range_centred_on_zero_agrees_with_either_sign():
    # [-100, 100] has centre 0: rule 2 with [200, 300], not rule 3.
    # r = 1, w = 0.5/0.5: s = 0.5*200 + 0.5*100 = 150, c = 0.5*0 + 0.5*250 = 125 -> [50, 200]
    faps, trace = rules.merge(prof("a", {4: (-100, 100)}), prof("b", {4: (200, 300)}),
                              Factors(1.0, 1.0, 0.5, 0.5))
    assert trace[4].rule == rules.RULE2
    assert faps == {4: (50, 200)}


def test_rule4_in_one_profile_only():
    # Only in the first: (r1 / 2) X1 = 0.25 * [400, 560] = [100, 140].
    # Only in the second: (r2 / 2) X2 = 1.5 * [-240, -160] = [-360, -240].
    faps, trace = rules.merge(prof("a", {3: (400, 560)}), prof("b", {5: (-240, -160)}),
                              Factors(0.5, 3.0, 0.9, 0.1))
    assert faps == {3: (100, 140), 5: (-360, -240)}
    assert trace[3].rule == trace[5].rule == rules.RULE4
    assert trace[3].r == (0.5, None) and trace[5].r == (None, 3.0)


def test_same_category_rule():
    # r = 1.5: [400, 560] -> [600, 840]; [-240, -160] -> [-360, -240]; [-5, 5] -> [-7.5, 7.5] -> [-8, 8]
    faps, trace = rules.same_category(prof("fear", {3: (400, 560), 5: (-240, -160), 4: (-5, 5)}), 1.5)
    assert faps == {3: (600, 840), 5: (-360, -240), 4: (-8, 8)}
    assert all(t.rule == rules.SAME_CATEGORY for t in trace.values())


def test_unidirectional_clipping_is_traced():
    # open_jaw [0, 400] with r1 = 2, w1 = 1: s = 800, c = 200 -> [-200, 600] -> clipped to [0, 600]
    faps, trace = rules.merge(prof("a", {3: (0, 400)}), prof("b", {3: (0, 10)}),
                              Factors(2.0, 1.0, 1.0, 0.0))
    assert faps == {3: (0, 600)}
    assert any("clipped at 0" in n for n in trace[3].notes)


def test_unidirectional_fap_turned_negative_is_dropped():
    # A negative ratio (signed activation) turns open_jaw [400, 560] into [-140, -100]: clipped
    # to [0, 0], dropped, and the trace says so.
    faps, trace = rules.merge(prof("a", {3: (400, 560)}), prof("b", {31: (10, 20)}),
                              Factors(-0.5, 1.0, 0.5, 0.5))
    assert 3 not in faps
    assert trace[3].result is None and "clipped to [0, 0]" in trace[3].notes[0]


def test_arc_across_zero():
    arc = wheel.arc_between(350.0, 20.0)
    assert arc.span == pytest.approx(30.0)
    assert arc.position(5.0) == pytest.approx(0.5)       # 15 of 30 degrees
    assert arc.position(355.0) == pytest.approx(1 / 6)
    reverse = wheel.arc_between(20.0, 350.0)
    assert reverse.span == pytest.approx(-30.0)
    assert reverse.position(5.0) == pytest.approx(0.5)
    assert reverse.position(15.0) == pytest.approx(1 / 6)
    assert not 0 <= arc.position(100.0) <= 1


def test_adjacent_pair_wraps_around():
    anchors = [("joy", 13.6), ("surprise", 50.2), ("sadness", 229.6)]
    assert wheel.adjacent_pair(333.4, anchors) == ("sadness", "joy")
    assert wheel.adjacent_pair(5.0, anchors) == ("sadness", "joy")
    assert wheel.adjacent_pair(30.0, anchors) == ("joy", "surprise")


def test_generate_across_zero_degrees(lexicon, library):
    # (-1, 2): atan2 -> 333.43 deg, between sadness (sad: 229.64 deg) and joy (delighted: 13.57 deg)
    result = generate(Request(activation=-1.0, evaluation=2.0), lexicon, library)
    ctx = result.context
    assert ctx["pair"] == ["sadness", "joy"]
    omega = math.degrees(math.atan2(-1, 2)) % 360
    sad = math.degrees(math.atan2(-2.0, -1.7)) % 360
    joy = math.degrees(math.atan2(0.7, 2.9)) % 360
    t = (omega - sad) / (joy + 360 - sad)
    assert ctx["t"] == pytest.approx(t)
    assert (ctx["w1"], ctx["w2"]) == pytest.approx((1 - t, t))
    assert (ctx["r1"], ctx["r2"]) == pytest.approx(((-1 + 4) / (-2 + 4), (-1 + 4) / (0.7 + 4)))


def test_as_printed_weights_swap(lexicon, library):
    default = generate(Request(term="depressed"), lexicon, library).context
    printed = generate(Request(term="depressed", options=Options(weights="as-printed")),
                       lexicon, library).context
    assert (printed["w1"], printed["w2"]) == pytest.approx((default["w2"], default["w1"]))


def test_pair_that_does_not_hold_the_point(lexicon, library):
    # delighted (13.6 deg) is not on the fear (145.0) - sadness (229.6) arc
    request = Request(term="delighted", pair=("fear", "sadness"))
    with pytest.raises(RuleError, match="not on the arc"):
        generate(request, lexicon, library)
    clamped = generate(Request(term="delighted", pair=("fear", "sadness"),
                               options=Options(clamp=True)), lexicon, library)
    # 13.6 deg is 131.4 deg before fear and 144 deg past sadness: it snaps to fear's end, t = 0
    assert clamped.context["t"] == 0.0
    assert "clamped" in clamped.context["notes"][0]
    trace = clamped.candidates[0].trace
    assert all(any("clamped" in n for n in t.notes) for t in trace.values())


def test_same_category_words(lexicon, library):
    # worried (0.4) in fear's category, anchor afraid (1.4): r = (0.4 + 4) / (1.4 + 4) = 0.8148
    result = generate(Request(term="worried"), lexicon, library)
    assert result.context["mode"] == "same category"
    assert result.context["r"] == pytest.approx(4.4 / 5.4)
    fear0 = result.candidates[0]
    # open_jaw [400, 560] * 0.8148 = [325.9, 456.3] -> [326, 456]
    assert fear0.faps[3] == (326, 456)
    assert len(result.candidates) == len(library["fear"])


def test_literal_angle_cannot_pick_adjacent_pair(lexicon, library):
    with pytest.raises(RuleError, match="name the pair"):
        generate(Request(activation=1.0, evaluation=1.0, options=Options(angle="atan")),
                 lexicon, library)
    with pytest.raises(RuleError, match="divides by zero"):
        wheel.angle(1.0, 0.0, "atan")
