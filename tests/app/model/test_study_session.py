"""The study mode's model without Qt, over a real store: the keys, the order, the phases, the
answer stored before the next face, the time taken, Backspace, corrections, resuming, a clip."""

from __future__ import annotations

import pytest

from fapreview.app.model.study_ports import TrialView
from fapreview.app.model.study_session import StudySession
from fapreview.core.errors import FapreviewError
from fapreview.core.generate import Options, Request, generate


@pytest.fixture
def study(store, lexicon, library) -> int:
    """Study 1: depressed's candidates 1 and 2 (two samples each), open to any reviewer."""
    store.store.add_result(generate(Request("depressed", options=Options(samples=2)), lexicon, library),
                           "lena")
    return store.store.studies.create("s", "lena", ["1", "2"], seed=9)


def _session(store, study, clock, name="kim") -> StudySession:
    return StudySession(store.studies(), study, name, clock=clock)


def on(s: StudySession) -> TrialView:
    """The trial on screen (the tests below never run past the last)."""
    assert s.trial is not None
    return s.trial


def test_keys_answer_in_order_and_each_answer_is_stored_before_the_next_face(store, study, clock):
    s = _session(store, study, clock)
    order = store.store.studies.progress(study, "kim").session.blind
    assert on(s).number == order[0] and on(s).phase == "blind" and on(s).intended is None
    assert s.options() == [("1", "depressed"), ("2", "neutral"), ("3", "none of these")]
    assert s.prompt() == "Which emotion does this face show?" and "depressed" not in s.progress()[2]
    assert not s.press("4") and not s.press("x")  # no fourth choice; not a number
    clock.t += 2.5
    assert s.press("1") and s.step == "intensity" and s.prompt().startswith("How intense is it?")
    assert [k for k, _ in s.options()] == ["1", "2", "3", "4", "5"] and not s.press("6")
    s.press("4")
    assert s.step == "confidence" and store.store.studies.answers(study)[1] == []
    s.press("5")
    stored, = store.store.studies.answers(study)[1]
    assert (stored.number, stored.label, stored.intensity, stored.confidence, stored.seconds) == (
        order[0], "depressed", 4, 5, 2.5)
    assert on(s).number == order[1] and s.picked == {} and s.progress()[:2] == (1, 8)


def test_the_informed_phase_shows_the_word_and_asks_for_similarity(store, study, clock):
    s = _session(store, study, clock)
    for _ in range(4):
        for key in "121":
            s.press(key)
    assert on(s).phase == "informed" and on(s).intended == "depressed"
    assert s.prompt() == "How similar is this face to “depressed”?  1 = not at all … 7 = the same"
    assert s.state.last_blind is None and not s.back()  # blind answers are final now
    for key in "7654":
        s.press(key)
    assert s.done and s.prompt().startswith("Thank you: all 8 answers are stored")
    assert sorted(a.similarity for a in store.store.studies.answers(study)[1] if a.phase == "informed") == [4, 5, 6, 7]


def test_backspace_takes_a_key_back_then_corrects_the_last_answer(store, study, clock):
    s = _session(store, study, clock)
    first = on(s).number
    for key in "134":
        s.press(key)
    s.press("2")
    assert s.back() and s.picked == {}  # the key just given
    assert s.back() and s.correcting and on(s).number == first  # the answer before
    assert "correcting your last answer" in s.progress()[2]
    for key in "255":
        s.press(key)
    log = store.store.studies.answers(study)[1]
    assert [(a.label, a.supersedes) for a in log] == [("depressed", None), ("neutral", log[0].id)]
    assert not s.correcting and on(s).number != first
    s.back()
    assert s.correcting and s.back() and not s.correcting  # Backspace again: leave it as it was


def test_a_new_session_resumes_at_the_first_face_left(store, study, clock):
    s = _session(store, study, clock)
    for key in "111222":
        s.press(key)
    again = _session(store, study, clock)
    assert on(again).number == on(s).number and again.progress()[:2] == (2, 8)


def test_an_answer_that_fails_can_be_sent_again_and_is_stored_once(store, study, clock):
    s = _session(store, study, clock)
    real = s.port

    class Flaky:
        def __init__(self):
            self.calls = 0

        def __getattr__(self, name):
            return getattr(real, name)

        def answer(self, *args, **kwargs):
            self.calls += 1
            stored = real.answer(*args, **kwargs)
            if self.calls == 1:
                raise FapreviewError("the server went away (the answer was stored, not acknowledged)")
            return stored

    s.port = Flaky()
    s.press("1")
    s.press("2")
    with pytest.raises(FapreviewError):
        s.press("3")
    assert s.step == "confidence" and on(s).number == store.store.studies.progress(study, "kim").session.blind[0]
    s.press("3")  # the same answer again, with its UUID: stored once
    assert len(store.store.studies.answers(study)[1]) == 1 and s.progress()[:2] == (1, 8)


def test_a_clip_study_plays_the_animated_expression(store, lexicon, library, clock):
    store.store.add_result(generate(Request("depressed", options=Options(samples=1)), lexicon, library), "lena")
    sid = store.store.studies.create("clip", "lena", ["1"], mode="clip", seed=1)
    s = _session(store, sid, clock)
    keys = s.render_keys()
    assert s.clip and len(keys) == len(set(s.player.frames)) and s.player.playing
    assert s.face_key() is None  # nothing rendered yet
    s.player.mark_ready(s.player.frames[0])
    assert s.face_key() == s.player.frames[0]
    apex = s.player.frames[s.player.timing.apex_frame]
    assert dict(apex.values) == {f: v for f, v in on(s).values.items() if v}
