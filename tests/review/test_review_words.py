"""Issue #21 (2, 10, 19) and #20's name rule, on the review commands: a word, a study's choice or
a reviewer's name typed with other spaces, letter case or Unicode form is the one stored; a
correction holding FAPs the head cannot show says so; a study report counts what its answers.csv
holds. On both engines."""

from __future__ import annotations

import csv
import io
import unicodedata
from pathlib import Path

import pytest

from review_helpers import make_result
from study_helpers import two_words
from fapreview.cli.main import main
from fapreview.review.store import Store
from fapreview.review.study.protocol import choice_list
from fapreview.review.study.records import NEUTRAL, NONE_OF_THESE

JOSE_NFC = unicodedata.normalize("NFC", "José")
JOSE_NFD = unicodedata.normalize("NFD", "José")


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# -------------------------------------------------------------------------------- 2. words
@pytest.mark.parametrize("again", [" depressed ", "DEPRESSED", "Depressed\u00a0"])
def test_a_word_typed_another_way_is_the_request_stored(target, capsys, again) -> None:
    db = str(target)
    assert run(capsys, "review", "add", "depressed", "--samples", "1", "--db", db)[0] == 0
    code, out, err = run(capsys, "review", "add", again, "--samples", "1", "--db", db)
    assert code == 2 and "already stored as request 1" in err and out == ""
    with Store.open(target) as store:
        assert [r.label for r in store.candidates()] == ["depressed"] * 4


def test_a_word_is_stored_as_kept_not_as_typed(target, capsys) -> None:
    db = str(target)
    assert run(capsys, "review", "add", "  SUSPICIOUS ", "--samples", "1", "--db", db)[0] == 0
    with Store.open(target) as store:
        assert {r.label for r in store.candidates()} == {"suspicious"}
        assert store.candidate(1).request.request.term == "suspicious"


TRES_NFC = unicodedata.normalize("NFC", "très")
TRES_NFD = unicodedata.normalize("NFD", "très")


def test_a_study_offers_one_choice_per_word_whatever_its_form() -> None:
    # one choice, composed and in lower case, whichever spellings the items' words came in
    choices = choice_list([TRES_NFC, TRES_NFD, "TRÈS", "depressed"], controls=False)
    assert choices == ("depressed", TRES_NFC, NEUTRAL, NONE_OF_THESE)  # main: three "très"


@pytest.mark.parametrize("typed", [TRES_NFD, unicodedata.normalize("NFD", " TRÈS "), TRES_NFC])
def test_a_study_label_typed_in_another_form_is_the_choice(store: Store, typed: str) -> None:
    store.add_result(make_result(TRES_NFC, candidates=1, samples=1), "lena")
    sid = store.studies.create("s", "lena", ["1/1"], panel=["ada"], seed=3)
    answer, = store.studies.answer(sid, 1, "ada", label=typed, intensity=2, confidence=2)
    assert answer.label == TRES_NFC  # main: "label 'tr\u0300s' is not in study 1's choice list"


# ---------------------------------------------------------------------- #20: reviewer names
def test_a_name_typed_decomposed_is_the_reviewer_typed_composed(target, capsys) -> None:
    db = str(target)
    with Store.open(target) as store:
        store.add_result(make_result(candidates=2, samples=1), "lena")
    assert run(capsys, "review", "approve", "1", "--reviewer", JOSE_NFC, "--db", db)[0] == 0
    code, out, err = run(capsys, "review", "reject", "1", "--reviewer", JOSE_NFD, "--db", db)
    assert code == 0 and "replacing #1" in out
    with Store.open(target) as store:
        assert store.reviewers() == [JOSE_NFC, "lena"]
        assert store.ensure_reviewer(" JOSÉ ") == JOSE_NFC
        assert [v.reviewer for v in store.history()] == [JOSE_NFC, JOSE_NFC]


@pytest.mark.parametrize("bad", ["ann\u200ba", "ann\ta", "\u202eanna"])
def test_a_name_that_cannot_be_seen_is_refused(target, capsys, bad) -> None:
    db = str(target)
    with Store.open(target) as store:
        store.add_result(make_result(candidates=1, samples=1), "lena")
    code, _, err = run(capsys, "review", "approve", "1", "--reviewer", bad, "--db", db)
    assert code == 2 and "reviewer name" in err and "U+" in err and len(err.splitlines()) == 1
    with Store.open(target) as store:
        assert store.history() == []


# --------------------------------------------------------------- 10. FAPs the head cannot show
@pytest.mark.parametrize("fap, name", [(29, "dilate_l_pupil"), (65, "raise_l_ear")])
def test_a_correction_the_head_cannot_show_says_so(target, capsys, fap, name) -> None:
    db = str(target)
    with Store.open(target) as store:
        store.add_result(make_result(candidates=1, samples=1), "lena")
    code, out, err = run(capsys, "review", "correct", "1/1", "--set", f"{fap}=10:20", "-m",
                         "try it", "--reviewer", "anna", "--db", db)
    assert code == 0 and "revision stored as candidate 2" in out
    assert (f"fapreview: warning: candidate 2: FAP {fap} ({name}) is kept, but the head cannot "
            "show it") in err


def test_a_library_correction_the_head_cannot_show_says_so(target, capsys) -> None:
    code, out, err = run(capsys, "archetypes", "correct", "fear-0", "--set", "66=5:9", "-m",
                         "ears", "--reviewer", "anna", "--db", str(target))
    assert code == 0 and out.startswith("fear-0.r1")
    assert "fear-0.r1: FAP 66 (raise_r_ear) is kept, but the head cannot show it" in err


def test_a_correction_the_head_shows_says_nothing(target, capsys) -> None:
    with Store.open(target) as store:
        store.add_result(make_result(candidates=1, samples=1), "lena")
    code, _, err = run(capsys, "review", "correct", "1/1", "--set", "3=10:20", "-m", "jaw",
                       "--reviewer", "anna", "--db", str(target))
    assert code == 0 and err == ""


# ----------------------------------------------------------------------- 19. report counts
def test_a_study_report_counts_what_answers_csv_holds(target, capsys, tmp_path: Path) -> None:
    db = str(target)
    with Store.open(target) as store:
        two_words(store)
        sid = store.studies.create("s", "lena", ["1/1", "1/2", "2/1"], panel=["ada", "ben"],
                                   seed=3)
        for who, numbers in (("ada", (1, 2)), ("ben", (1, 2, 3))):
            for number in numbers:
                store.studies.answer(sid, number, who, label="depressed", intensity=2,
                                     confidence=2)
        # two corrections while ada's blind phase is open: two more rows in the log
        store.studies.answer(sid, 1, "ada", label="SUSPICIOUS ", intensity=4, confidence=4,
                             correct=True)
        store.studies.answer(sid, 1, "ada", label="depressed", intensity=5, confidence=5,
                             correct=True)
    code, out, err = run(capsys, "study", "report", str(sid), "-o", str(tmp_path / "r"),
                         "--all", "--db", db)  # the lead's view
    assert code == 0, err
    rows = list(csv.DictReader(io.StringIO((tmp_path / "r" / "answers.csv").read_text())))
    assert len(rows) == 5 and {r["chosen"] for r in rows} == {"depressed"}
    assert ": 5 answers in 5 rows of answers.csv (a row per reviewer and face), 2 corrected " \
           "answers replaced;" in out  # main: "7 answers"
