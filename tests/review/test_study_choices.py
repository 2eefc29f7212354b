"""A study's choice list and panel: "neutral" beside "none of these" (the neutral face's right
answer), distractor words from the lexicon (nearest the items' words, or chosen) so that no word
is found by elimination, the ten keys' limit, and a warning or a refusal when an item's creator or
approver is on (or joins) the panel; on both engines where a store is involved.

The lexicon's words by hand (activation, evaluation; the packaged lexicon): depressed (-0.3, -2.5),
suspicious (0.2, -2.8), disgusted (-0.4, -2.8), guilty (-1.0, -2.3), worried (0.4, -2.1),
afraid (1.4, -2.0), sad (-2.0, -1.7), angry (1.3, -3.0), ... Distance to the nearer of depressed
and suspicious: disgusted sqrt(0.1^2 + 0.3^2) = 0.316; guilty sqrt(0.7^2 + 0.2^2) = sqrt(0.53) =
0.728 (to depressed); worried sqrt(0.2^2 + 0.7^2) = sqrt(0.53) = 0.728 (to suspicious), a tie that
the name breaks (guilty first); angry sqrt(1.1^2 + 0.2^2) = 1.118. For depressed alone, suspicious
is sqrt(0.5^2 + 0.3^2) = 0.583, after disgusted.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from study_helpers import two_words
from fapreview.cli.main import main
from fapreview.core.lexicon import ARCHETYPES, load_lexicon
from fapreview.core.library import load_library
from fapreview.review.store import Store
from fapreview.review.study.protocol import (StudyError, check_distractors, choice_list,
                                             control_specs, default_distractors)
from fapreview.review.study.records import NEUTRAL, NONE_OF_THESE

D, S = "depressed", "suspicious"


def test_the_choice_list_ends_with_neutral_and_none_of_these() -> None:
    assert choice_list({S, D}, False) == (D, S, NEUTRAL, NONE_OF_THESE)
    assert choice_list({D}, False, ("guilty", D)) == (D, "guilty", NEUTRAL, NONE_OF_THESE)
    assert choice_list({D}, True) == tuple(sorted({*ARCHETYPES, D})) + (NEUTRAL, NONE_OF_THESE)
    neutral = control_specs(load_library())[-1]
    assert (neutral.intended, neutral.source["profile"]) == (NEUTRAL, NEUTRAL)


def test_default_distractors_are_the_lexicons_nearest_words_as_room_allows() -> None:
    lexicon = load_lexicon()
    assert default_distractors(lexicon, {D, S}, False) == ("disgusted", "guilty")  # the tie: by name
    assert default_distractors(lexicon, {D, S}, False, 3) == ("disgusted", "guilty", "worried")
    assert default_distractors(lexicon, {D}, False) == ("disgusted", S)
    assert default_distractors(lexicon, {D}, True) == ("disgusted",)  # 6 + 1 + 2 fixed: room for 1
    assert default_distractors(lexicon, {D, S}, True) == ()  # ten already
    assert default_distractors(lexicon, {"a word of no lexicon"}, False) == ()


@pytest.mark.parametrize("words, message", [
    (["sad", " sad "], "the distractor .sad. is given twice"),
    ([""], "a distractor is a word of 1-100 printable characters"),
    (["nope"], "the distractor 'nope' is not a word of the lexicon"),
])
def test_bad_distractors_are_refused(words: list[str], message: str) -> None:
    with pytest.raises(StudyError, match=message):
        check_distractors(words, load_lexicon())


def test_distractors_are_kept_with_the_study_and_the_ten_keys_still_hold(store: Store) -> None:
    two_words(store)
    sid = store.studies.create("d", "lena", ["1/1", "2/1"], distractors=["guilty", "worried"], seed=1)
    study = store.studies.get(sid)
    assert study.choices == (D, "guilty", S, "worried", NEUTRAL, NONE_OF_THESE)
    assert study.settings.distractors == ("guilty", "worried")
    with pytest.raises(StudyError, match="at most 10 choices .* would make 11: anger, depressed, "):
        store.studies.create("e", "lena", ["1/1"], controls=control_specs(load_library()),
                             distractors=["guilty", "worried"], seed=1)
    assert [s.id for s in store.studies.list()] == [sid]


def test_the_command_line_takes_distractors_by_number_or_by_word(tmp_path: Path,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    db = str(tmp_path / "r.sqlite3")
    with Store.open(db) as store:
        two_words(store)
    for given, wanted in (([], ("disgusted", "guilty")), (["--distractors", "0"], ()),
                          (["--distractors", "1"], ("disgusted",)),
                          (["--distractors", "angry,sad"], ("angry", "sad"))):
        assert main(["study", "create", "s", "--items", "1", "2", "--seed", "1", "--db", db,
                     "--reviewer", "lena", *given]) == 0
        sid = int(capsys.readouterr().out)
        with Store.open(db) as store:
            assert store.studies.get(sid).settings.distractors == wanted
    assert main(["study", "create", "s", "--items", "1", "--db", db, "--distractors", "nope"]) == 2
    assert "the distractor 'nope' is not a word of the lexicon" in capsys.readouterr().err


def test_an_items_creator_or_approver_on_the_panel_is_warned_of_or_refused(
        store: Store, target: str | Path, capsys: pytest.CaptureFixture[str]) -> None:
    two_words(store)  # lena stored both requests
    store.record_verdict("ben", "2/1", "approve")
    store.record_verdict("cy", "1", "approve")  # the candidate: each of its samples
    store.record_verdict("dee", "2/2", "reject")
    sid = store.studies.create("w", "lena", ["1/1", "2/1"], panel=["lena", "ben", "cy", "dee"], seed=1)
    found = {(o.name, o.item, o.how) for o in store.studies.own_items(sid)}
    assert found == {("lena", "1/1", "created"), ("lena", "2/1", "created"),
                     ("ben", "2/1", "approved"), ("cy", "1/1", "approved")}
    with pytest.raises(StudyError, match="ben approved item 2/1.*not blind \\(--own-items refuse\\)"):
        store.studies.create("r", "lena", ["2/1"], panel=["ben"], own_items="refuse", seed=1)
    assert [s.id for s in store.studies.list()] == [sid]
    # an open panel refuses them when they join, and takes the others
    sid = store.studies.create("open", "lena", ["2/1"], own_items="refuse", seed=1)
    with pytest.raises(StudyError, match="ben approved item 2/1"):
        store.studies.start(sid, "ben")
    with pytest.raises(StudyError, match="lena created item 2/1"):
        store.studies.answer(sid, 1, "lena", label=S, intensity=1, confidence=1)
    assert store.studies.start(sid, "dee").session is not None
    assert store.studies.answers(sid)[1] == [] and "ben" not in store.studies.answers(sid)[2]
    # the command line warns, on stderr, and stores the study
    code = main(["study", "create", "cli", "--items", "1/1", "--panel", "cy,eve", "--seed", "1",
                 "--db", str(target), "--reviewer", "lena"])
    err = capsys.readouterr().err
    assert code == 0 and re.search(r"^fapreview: warning: on the panel of study \d+, cy approved item 1/1:"
                                   r" they know what those faces are meant to show", err, re.MULTILINE)
