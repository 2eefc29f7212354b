"""Corrections as data: checked as profiles are, applied to a parent, diffed, refused when empty."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fapreview.core.correction import Correction, CorrectionError, diff_profiles
from fapreview.cli.correction_words import parse_correction
from fapreview.core.profile import Profile

PARENT = Profile.create("sadness-0", {19: (-310, -110), 21: (-310, -110), 31: (40, 160), 3: (0, 100)})


def test_set_drop_and_add_give_the_hand_computed_profile_and_diff():
    c = parse_correction("the eyes should close, not open", sets=["19=50:150", "close_b_r_eyelid=0:40"],
                         drops=["3"])
    done = c.revise(PARENT, "sadness-0 r1", {"kind": "corrected"})
    assert dict(done.profile.faps) == {19: (50, 150), 21: (-310, -110), 31: (40, 160), 22: (0, 40)}
    assert [(ch.fap, ch.kind, ch.before, ch.after) for ch in done.changes] == [
        (3, "dropped", (0, 100), None), (19, "changed", (-310, -110), (50, 150)),
        (22, "added", None, (0, 40))]
    assert done.sample is None
    assert done.profile.provenance["kind"] == "corrected"


def test_a_value_edit_gives_the_edited_sample_with_added_faps_at_their_centre():
    c = parse_correction("wider brows", sets=["33=10:31"], values=["31=150"])
    done = c.revise(PARENT, "x", {}, on_screen={19: -200, 21: -210, 31: 90, 3: 40})
    # 33 is new: the centre of [10, 31] is 20.5, rounded half away from zero to 21
    assert done.sample == {3: 40, 19: -200, 21: -210, 31: 150, 33: 21}


@pytest.mark.parametrize("sets, values, drops, match", [
    (["3=-10:20"], [], [], "unidirectional"),
    (["19=200:100"], [], [], "above upper bound"),
    (["2=0:10"], [], [], "high level"),
    (["69=0:10"], [], [], "does not exist"),
    (["19=1.5:3"], [], [], "FAP=LO:HI"),
    (["19=1:3", "19=2:4"], [], [], "set twice"),
    (["19=1:3"], [], ["19"], "both set and dropped"),
    ([], [], ["33"], "not in 'sadness-0'"),
    ([], ["40=3"], [], "not in the corrected profile"),
    ([], ["31=500"], [], "outside the corrected range"),
    (["31=0:20"], ["19=-250"], [], "set its value too"),
    ([], [], ["3", "19", "21", "31"], "drops every FAP"),
    (["19=-310:-110"], [], [], "changes nothing"),
    ([], ["31=90"], [], "changes nothing"),
])
def test_bad_corrections_are_refused_with_what_and_where(sets, values, drops, match):
    with pytest.raises(CorrectionError, match=match):
        parse_correction("a reason", sets, values, drops).revise(
            PARENT, "x", {}, on_screen={19: -200, 21: -210, 31: 90, 3: 40})


@pytest.mark.parametrize("reason", ["", "   "])
def test_a_correction_needs_a_reason(reason):
    with pytest.raises(CorrectionError, match="reason"):
        Correction(reason, {19: (1, 2)})


def test_a_value_edit_needs_a_sample():
    with pytest.raises(CorrectionError, match="an edited value belongs to a sample"):
        parse_correction("r", values=["31=100"]).revise(PARENT, "x", {})


@pytest.mark.parametrize("make, remedy", [
    (lambda: Correction("  ", {19: (1, 2)}), "reason"),
    (lambda: Correction("r", {2: (0, 10)}), None),
    (lambda: Correction("r", {19: (200, 100)}), None),
    (lambda: Correction("r", drop=frozenset({70})), None),
    (lambda: Correction("r", values={31: 10**9}), None),
    (lambda: Correction("r", values={40: 3}).revise(PARENT, "x", {}, on_screen={}), "range"),
    (lambda: Correction("r", {31: (0, 20)}, values={19: -250}).revise(
        PARENT, "x", {}, on_screen={19: -200, 21: -210, 31: 90, 3: 40}), "value"),
    (lambda: Correction("r", values={31: 100}).revise(PARENT, "x", {}), "a sample"),
])
def test_the_cores_messages_name_no_flag_and_say_what_answers_them(make, remedy):
    """The app's editor shows these messages as they are: no "--set", "-m" or "--value" in them;
    the command line adds its flags from the remedies (``fapreview.cli.common.REMEDY_FLAGS``)."""
    from fapreview.cli.common import REMEDY_FLAGS, message_with_flags

    with pytest.raises(CorrectionError) as info:
        make()
    text = str(info.value)
    assert "--" not in text and "-m" not in text, text
    assert info.value.remedies == (() if remedy is None else (remedy,))
    if remedy is not None:
        assert message_with_flags(info.value).endswith(f"({REMEDY_FLAGS[remedy]})")


ranges = st.integers(-500, 500).flatmap(lambda lo: st.tuples(st.just(lo), st.integers(lo, 500)))


@given(st.dictionaries(st.sampled_from([19, 21, 31, 33, 50]), ranges, min_size=1),
       st.sets(st.sampled_from([3, 19, 21, 31])))
def test_applying_a_correction_gives_exactly_its_diff(sets, drops):
    drops -= set(sets)
    if set(PARENT.faps) - drops == set() and not sets:
        return
    c = Correction("r", sets, frozenset(drops))
    new = c.apply(PARENT, "x", {})
    changes = diff_profiles(PARENT.faps, new.faps)
    rebuilt = {f: r for f, r in PARENT.faps.items()}
    for ch in changes:
        if ch.after is None:
            del rebuilt[ch.fap]
        else:
            rebuilt[ch.fap] = ch.after
    assert rebuilt == dict(new.faps)
    assert {ch.fap for ch in changes} <= set(sets) | drops
