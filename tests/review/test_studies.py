"""Recognition studies in the store, on both engines: a study holds its items, controls, panel and
protocol; each reviewer's order is drawn from the recorded seed and kept; answers are append-only
rows; every bad input is one line and stores nothing; the study's figures drive the approval
policies and the export's provenance."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from review_helpers import make_result, raw_connection, raw_errors
from study_helpers import MEDIANS, RATES, numbers, run_panel, two_words
from fapreview.core.errors import UnknownTargetError
from fapreview.core.lexicon import ARCHETYPES
from fapreview.core.library import load_library
from fapreview.core.profile import centre_value
from fapreview.core.review_terms import Target
from fapreview.review.errors import PolicyError
from fapreview.review.export import build_export
from fapreview.review.policies import parse_policy
from fapreview.review.store import Store
from fapreview.review.study.protocol import StudyError, control_specs, draw_session, numbering
from fapreview.review.study.records import NEUTRAL, NONE_OF_THESE


@pytest.fixture
def study(store: Store) -> int:
    """Study 1 of candidates 1 and 2 (four samples), with the controls, panel anna and bob."""
    two_words(store)
    return store.studies.create("pilot", "lena", ["1", "2"], controls=control_specs(load_library()),
                                panel=["bob", "anna"], seed=11)


def test_the_first_study_is_1_and_holds_items_controls_panel_and_protocol(store: Store, study: int) -> None:
    assert study == 1
    s = store.studies.get(1)
    assert (s.name, s.created_by, s.seed, s.panel) == ("pilot", "lena", 11, ("anna", "bob"))
    assert s.choices == tuple(sorted({*ARCHETYPES, "depressed", "suspicious"})) + (NEUTRAL, NONE_OF_THESE)
    assert [str(t.target) for t in sorted(s.items, key=lambda t: str(t.target))] == ["1/1", "1/2", "2/1", "2/2"]
    assert [t.intended for t in sorted(s.items, key=lambda t: str(t.target))] == ["depressed"] * 2 + ["suspicious"] * 2
    detail = store.candidate(1)
    assert s.trial(numbers(store, 1)["1/2"]).values == detail.samples[1].sample.values
    library = load_library()
    joy0 = next(t for t in s.controls if t.source["profile"] == "joy-0")
    assert joy0.intended == "joy" and joy0.values == {f: centre_value(r) for f, r in library["joy"][0].faps.items()}
    neutral = next(t for t in s.controls if t.source["profile"] == "neutral")
    assert neutral.values == {} and neutral.intended == NEUTRAL
    assert len(s.controls) == 13 and sorted(t.number for t in s.trials) == list(range(1, 18))
    # trial i (items first, then controls, as given) got number numbering[i]: shuffled by the seed
    order = numbering(17, 11)
    assert order != list(range(1, 18)) and [t.number for t in
                                            sorted(s.trials, key=lambda t: order.index(t.number))][:4] == order[:4]
    assert store.studies.list()[0].items == 4 and store.check().ok


def test_each_reviewer_gets_their_own_order_drawn_from_the_seed_and_kept(store: Store, study: int) -> None:
    s = store.studies.get(study)
    anna = store.studies.start(study, "anna")
    assert anna.session is not None and anna.session == draw_session(s, "anna", anna.session.created)
    assert sorted(anna.session.blind) == list(range(1, 18))
    assert sorted(anna.session.informed) == sorted(t.number for t in s.items)
    bob = store.studies.start(study, "bob").session
    assert bob is not None and bob.blind != anna.session.blind and bob.seed != anna.session.seed
    again = store.studies.start(study, "anna")
    assert again.session == anna.session  # recorded once, read back
    assert anna.next is not None and anna.next == ("blind", s.trial(anna.session.blind[0]))


def test_a_reviewer_resumes_at_the_first_trial_of_their_order_left(store: Store, study: int) -> None:
    started = store.studies.start(study, "anna").session
    assert started is not None
    order = started.blind
    for n in order[:3]:
        store.studies.answer(study, n, "anna", label="joy", intensity=2, confidence=3, seconds=1.0)
    p = store.studies.progress(study, "anna")
    assert p.next is not None and p.next[1].number == order[3] and p.done("blind") == 3


def test_answers_are_append_only_and_a_correction_supersedes(store: Store, study: int) -> None:
    started = store.studies.start(study, "anna").session
    assert started is not None
    n = started.blind[0]
    first, = store.studies.answer(study, n, "anna", label="Joy ", intensity=2, confidence=3, seconds=4.5)
    assert (first.label, first.intensity, first.confidence, first.seconds) == ("joy", 2, 3, 4.5)
    fixed, = store.studies.answer(study, n, "anna", label="fear", intensity=4, confidence=5, correct=True)
    assert fixed.supersedes == first.id
    assert store.studies.progress(study, "anna").current[(n, "blind")].label == "fear"
    conn = raw_connection(store)
    try:
        for sql in ("UPDATE study_answers SET label = 'anger'", "DELETE FROM study_answers",
                    "UPDATE study_sessions SET seed = 1"):
            with pytest.raises(raw_errors(), match="append-only"):
                conn.execute(sql)
    finally:
        conn.close()
    _, log, _ = store.studies.answers(study)
    assert [a.label for a in log] == ["joy", "fear"]


def test_an_answer_sent_again_with_its_uuid_is_stored_once(store: Store, study: int) -> None:
    uid = "3f1c2a8e-4b7d-4f0e-9a61-2d5c8b7e6f10"
    once = store.studies.answer(study, 1, "anna", label="joy", intensity=1, confidence=1, uuid=uid)
    assert store.studies.answer(study, 1, "anna", label="joy", intensity=1, confidence=1, uuid=uid) == once
    assert len(store.studies.answers(study)[1]) == 1


@pytest.mark.parametrize("case, message", [
    (dict(reviewer="carl"), "carl is not on the panel of study 1 \\(anna, bob\\)"),
    (dict(number=99), "study 1 has no item 99 \\(its items are numbered 1-17\\)"),
    (dict(label="sad"), "label 'sad' is not in study 1's choice list \\(anger, depressed, "),
    (dict(intensity=0), "intensity is a whole number 1-5, not 0"),
    (dict(confidence=6), "confidence is a whole number 1-5, not 6"),
    (dict(label=None), "a blind answer gives --label, --intensity and --confidence together"),
    (dict(label=None, intensity=None, confidence=None), "an answer gives --label"),
    (dict(seconds=-1.0), "the time taken must be 0 seconds or more"),
    (dict(correct=True), "there is no blind answer of yours to item 1 to correct"),
])
def test_a_bad_answer_is_one_line_and_stores_nothing(store: Store, study: int, case: dict, message: str) -> None:
    args: dict[str, Any] = dict(number=1, reviewer="anna", label="joy", intensity=3, confidence=3)
    args.update(case)
    with pytest.raises(StudyError, match=message) as caught:
        store.studies.answer(study, args.pop("number"), args.pop("reviewer"), **args)
    assert "\n" not in str(caught.value)
    assert store.studies.answers(study)[1] == []


def test_the_protocols_order_of_phases_is_held(store: Store, study: int) -> None:
    s = store.studies.get(study)
    item = s.items[0].number
    control = s.controls[0].number
    store.studies.answer(study, item, "anna", label="joy", intensity=3, confidence=3)
    with pytest.raises(StudyError, match="answered item .* in the blind phase already"):
        store.studies.answer(study, item, "anna", label="fear", intensity=3, confidence=3)
    with pytest.raises(StudyError, match="give it once all your blind answers are in \\(16 of 17 left\\)"):
        store.studies.answer(study, item, "anna", similarity=5)
    with pytest.raises(StudyError, match="give it once all your blind answers are in"):
        store.studies.answer(study, control, "anna", similarity=5)  # says nothing of what it is
    _blind_all_but(store, study, "anna", item)
    with pytest.raises(StudyError, match="are final: they are all in"):  # no word shown yet, but
        store.studies.answer(study, item, "anna", label="fear", intensity=3, confidence=3, correct=True)
    with pytest.raises(StudyError, match="is a control: it has no informed phase"):
        store.studies.answer(study, control, "anna", similarity=5)
    with pytest.raises(StudyError, match="similarity is a whole number 1-7, not 8"):
        store.studies.answer(study, item, "anna", similarity=8)
    store.studies.answer(study, item, "anna", similarity=6, seconds=2.0)
    with pytest.raises(StudyError, match="blind answers to study 1 are final"):
        store.studies.answer(study, item, "anna", label="fear", intensity=3, confidence=3, correct=True)
    store.studies.answer(study, item, "anna", similarity=7, correct=True)  # informed: corrected
    assert store.studies.progress(study, "anna").current[(item, "informed")].similarity == 7


def _blind_all_but(store: Store, study: int, who: str, done: int) -> None:
    for t in store.studies.get(study).trials:
        if t.number != done:
            store.studies.answer(study, t.number, who, label="joy", intensity=1, confidence=1)


def test_a_bad_study_is_one_line_and_stores_nothing(store: Store) -> None:
    two_words(store)
    store.add_result(make_result("x", candidates=1, samples=1), "lena")  # candidate 3
    point = store.add_result(make_result("y", candidates=1, samples=1), "lena")
    store.record_verdict("bob", "3/1", "reject")
    cases = [([], "a study needs at least one item"),
             (["1", "1/1"], "item 1/1 is given twice"),
             (["3"], "item 3/1 is rejected"),
             (["9"], "there is no candidate 9"),
             (["1/6"], "candidate 1 has no sample 6")]
    for items, message in cases:
        with pytest.raises((StudyError, UnknownTargetError), match=message):
            store.studies.create("s", "lena", items)
    with pytest.raises(StudyError, match="seed is a whole number"):
        store.studies.create("s", "lena", ["1"], seed=-1)
    with pytest.raises(StudyError, match="1-100 printable characters"):
        store.studies.create(" ", "lena", ["1"])
    with pytest.raises(StudyError, match="a still or a clip"):
        store.studies.create("s", "lena", ["1"], mode="video")  # type: ignore[arg-type]
    assert point and store.studies.list() == []


def test_a_point_request_or_too_many_words_is_refused(store: Store) -> None:
    from fapreview.core.jsonio import result_from_dict
    from review_helpers import result_dict

    raw = result_dict("p", candidates=1, samples=1)
    raw["request"].update(term=None, activation=0.4, evaluation=-2.1)
    store.add_result(result_from_dict(raw, "test"), "lena")  # candidate 1: a point
    with pytest.raises(StudyError, match="made for the point \\(0.4, -2.1\\), not a word"):
        store.studies.create("s", "lena", ["1"])
    for word in ("w1", "w2", "w3", "w4"):
        store.add_result(make_result(word, candidates=1, samples=1), "lena")  # candidates 2-5
    with pytest.raises(StudyError, match="at most 10 choices .* would make 12"):
        store.studies.create("s", "lena", ["2", "3", "4", "5"], controls=control_specs(load_library()))
    assert store.studies.list() == []


def test_study_policies_decide_from_the_panels_figures(store: Store) -> None:
    two_words(store)
    sid = store.studies.create("panel", "lena", ["1", "2"], seed=3)
    by = numbers(store, sid)
    run_panel(lambda n, who, **kw: store.studies.answer(sid, n, who, **kw), by)
    figures = store.studies.figures()
    expected: dict[str, tuple[object, object]] = {
        t: (pytest.approx(RATES[t]), MEDIANS[t]) for t in RATES}
    assert {str(t): (f.recognised, f.similarity) for t, f in figures.items()} == expected
    status = {str(t): s.status for t, s in store.statuses(policy="recognised>=0.6").items()}
    assert status == {"1": "approved", "1/1": "approved", "1/2": "approved",
                      "2": "approved", "2/1": "approved", "2/2": "rejected"}
    status = {str(t): s.status for t, s in store.statuses(policy="recognised>=0.6+similarity>=5").items()}
    assert status == {"1": "approved", "1/1": "approved", "1/2": "rejected",
                      "2": "approved", "2/1": "approved", "2/2": "rejected"}
    # combined with a verdict policy: nobody approved yet, so nothing is approved...
    assert {r.status for r in store.candidates(policy="majority+recognised>=0.6")} == {"pending"}
    store.record_verdict("lena", "1/2", "approve")
    store.record_verdict("lena", "2/2", "approve")  # ...and a failed study figure still rejects
    rows = {str(t): s.status for t, s in store.statuses(policy="majority+recognised>=0.6").items()}
    assert rows["1/2"] == "approved" and rows["2/2"] == "rejected" and rows["1/1"] == "pending"
    assert [r.status for r in store.candidates(policy="majority+recognised>=0.6")] == ["approved", "pending"]
    assert store.status("1/1", "similarity>=5") == "approved"
    store.add_result(make_result("x", candidates=2, samples=2), "lena")  # 3 and 4: never tested
    store.record_verdict("bob", "3", "reject")
    store.record_verdict("bob", "4/2", "approve")
    for policy, wanted in (("majority+recognised>=0.6", ["rejected", "pending"]),
                           ("recognised>=0.6", ["pending", "pending"])):
        listed = store.candidates(policy=policy)
        assert [r.status for r in listed[2:]] == wanted
        assert [(r.own_status, r.approved_samples) for r in listed[2:]] == [(w, 0) for w in wanted]
        assert store.statuses(policy=policy)[Target(4, 1)].status == "pending"  # not tested


@pytest.mark.parametrize("text, message", [("recognised>=1.5", "thresholds are 0-1"),
                                           ("similarity>=9", "thresholds are 0-7"),
                                           ("majority+unanimous", "study thresholds only"),
                                           ("majority+", "an empty part around a \\+ sign")])
def test_bad_study_policies_are_refused(text: str, message: str) -> None:
    with pytest.raises(PolicyError, match=message):
        parse_policy(text)


def test_the_export_records_each_approved_profiles_study_figures(store: Store, tmp_path: Path) -> None:
    two_words(store)
    sid = store.studies.create("panel", "lena", ["1", "2/2"], seed=3)
    by = numbers(store, sid)
    run_panel(lambda n, who, **kw: store.studies.answer(sid, n, who, **kw) if n in by.values() else None,
              {**by, "2/1": -1})
    report = build_export(store, parse_policy("recognised>=0.6"))
    profiles = json.loads(report.contents["profiles.json"])["profiles"]
    assert [p["provenance"]["candidate"]["store_id"] for p in profiles] == [1]
    study = profiles[0]["provenance"]["study"]
    assert study["candidate"] is None and sorted(study["samples"]) == ["0", "1"]
    assert study["samples"]["0"] == {"study_id": 1, "study": "panel", "item": by["1/1"],
                                     "intended": "depressed", "recognition_rate": 0.8,
                                     "blind_answers": 5, "similarity_median": 6.0,
                                     "informed_answers": 5}
    assert report.fap_files == ("depressed_fear0+sadness0_sample1.fap",
                                "depressed_fear0+sadness0_sample2.fap")


def test_a_copy_carries_the_studies(store: Store, tmp_path: Path) -> None:
    from fapreview.review.copy import copy_review

    two_words(store)
    sid = store.studies.create("panel", "lena", ["1", "2"], panel=["ada", "ben"], seed=3)
    store.studies.answer(sid, 1, "ada", label="depressed", intensity=2, confidence=2, seconds=0.25)
    report = copy_review(store, tmp_path / "copy.sqlite3")
    assert report.counts["study_answers"] == 1 and report.counts["study_panel"] == 2
    with Store.open(tmp_path / "copy.sqlite3") as copy:
        assert copy.studies.answers(sid) == store.studies.answers(sid)
        assert copy.studies.answer(sid, 2, "ben", label="depressed", intensity=1, confidence=1)[0].id == 2
