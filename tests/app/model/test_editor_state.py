"""The correction editor's state without Qt: the correction being built, checked as the core
checks it, what the corrected face shows, the FAP search and the marks."""

from __future__ import annotations

import pytest

from fapreview.app.model.editor import Editor, EditSource, slider_reach
from fapreview.core.correction import CorrectionError
from fapreview.core.profile import centre_value
from fapreview.core.review_terms import Target

FAPS = {3: (100, 300), 19: (-200, -50), 31: (20, 90)}
SAMPLE = {3: 250, 19: -100, 31: 60}


def sample_editor(**kw) -> Editor:
    return Editor(EditSource("candidate", "depressed · fear0+sadness0, sample 1", FAPS,
                             SAMPLE, Target(4, 0)), **kw)


def test_a_range_and_a_value_make_a_correction_and_a_preview():
    e = sample_editor()
    assert e.check() == "a correction needs a reason: say why the profile changes"
    e.set_reason("the jaw opens too far")
    assert e.check() == "the correction changes nothing: every range and value is as it was"
    e.set_range(3, 50, 200)  # the sample's 250 falls out: it follows to 200
    assert e.values[3] == 200 and 3 in e.edited
    c = e.correction()
    assert dict(c.ranges) == {3: (50, 200)} and dict(c.values) == {3: 200} and not c.drop
    assert e.check() == ""
    revised = e.revised()
    assert [str(ch) for ch in revised.changes] == ["FAP 3 (open_jaw): [100, 300] -> [50, 200]"]
    assert revised.sample == {3: 200, 19: -100, 31: 60}
    e.set_value(31, 80)
    assert e.preview_values() == {3: 200, 19: -100, 31: 80}
    assert dict(e.correction().values) == {3: 200, 31: 80}
    key = e.corrected_key("front", 256)
    assert dict(key.values) == {3: 200, 19: -100, 31: 80} and key.size == 256
    assert e.generated_key("front", 512).values == tuple(sorted(SAMPLE.items()))
    diff = e.difference_key("front", 256)  # the corrected face, coloured by its distance from the generated
    assert (diff.mode, diff.values, diff.size) == ("difference", key.values, 256)
    assert diff.base == tuple(sorted(SAMPLE.items()))
    e.revert()
    assert e.ranges == FAPS and e.values == SAMPLE and not e.edited


@pytest.mark.parametrize("edit, message", [
    (lambda e: e.set_range(3, -20, 100), "unidirectional and cannot go below 0"),
    (lambda e: e.set_range(19, -40, -90), "lower bound -40 is above upper bound -90"),
    (lambda e: e.set_reason("   "), "a correction needs a reason"),
])
def test_bad_input_is_refused_with_the_cores_message(edit, message):
    e = sample_editor()
    e.set_reason("why")
    e.set_range(31, 20, 120)
    assert e.check() == ""
    edit(e)
    assert message in e.check()
    with pytest.raises(Exception, match=message.split(" (")[0]):
        e.revised()


def test_adding_and_dropping_faps():
    e = sample_editor(cannot_show={43: "no tongue"})
    e.set_reason("brows")
    for bad, message in (("2", "high level"), (70, "FAP 70 does not exist"),
                         ("nose_wobble", "not a FAP number"), (31, "already in the profile")):
        with pytest.raises(CorrectionError, match=message):
            e.add(bad)
    assert "43 shift_tongue_tip (not shown by this head)" in dict(e.fap_choices("tongue")).values()
    assert e.add("raise_l_o_eyebrow") == 35 and e.ranges[35] == (0, 0)
    e.drop(35)
    e.drop(19)
    rows = {r.fap: r for r in e.rows()}
    assert 19 not in rows and e.dropped() == [19]
    assert rows[3].state == "" and rows[3].unidirectional and rows[3].reach[0] < 0
    e.add(43)
    e.set_range(43, 10, 50)
    rows = {r.fap: r for r in e.rows()}
    assert rows[43].state == "added" and rows[43].value == centre_value((10, 50))
    assert rows[43].not_shown == "no tongue"  # can be set, but marked
    c = e.correction()
    assert c.drop == frozenset({19}) and dict(c.ranges)[43] == (10, 50)
    assert 43 not in c.values  # its value is its range's centre, as the core's sample puts it
    assert e.check() == ""
    choices = dict(e.fap_choices("jaw"))
    assert 3 not in choices and choices[15] == "15 shift_jaw" and 14 in choices
    assert [n for n, _ in e.fap_choices("4")][:3] == [4, 14, 24]
    assert all(3 <= n <= 68 for n, _ in e.fap_choices())
    assert 43 not in dict(e.fap_choices("tongue"))  # added: no longer offered


def test_a_library_profile_has_no_sample_values():
    e = Editor(EditSource("archetype", "sadness-0", FAPS, None, profile_name="sadness-0"))
    assert not e.edits_values
    assert e.values == {f: centre_value(r) for f, r in FAPS.items()}
    with pytest.raises(CorrectionError, match="no sample is on screen"):
        e.set_value(3, 120)
    e.set_range(3, 100, 200)
    assert e.values[3] == 150  # the face shows the new centre
    e.set_reason("mouth")
    assert dict(e.correction().values) == {} and e.check() == ""


def test_the_slider_reaches_past_the_range_and_below_zero():
    lo, hi = slider_reach(3, (100, 300))
    assert lo < 0 and hi >= 300
    assert slider_reach(19, (-2000, 10))[0] <= -2000
