"""No peeking on the command line, on both engines: a named reviewer sees neither other reviewers'
verdicts nor the status of a candidate or sample before judging it; ``--all`` is the lead's view,
recorded; with nobody named a file refuses (it has no role to fall back on) and a server reads as
the connecting role (here the superuser, who is no reviewer: everything)."""

from __future__ import annotations

from pathlib import Path

import pytest

from review_helpers import make_result
from fapreview.cli.main import main
from fapreview.review.store import Store

HIDDEN = "hidden until you judge it (--all: the lead's view)"


@pytest.fixture
def db(target: str | Path, monkeypatch: pytest.MonkeyPatch) -> str:
    """Candidates 1 and 2 (two samples each): bob approves 1 as a whole, carl rejects 1/1."""
    monkeypatch.delenv("FAPREVIEW_REVIEWER", raising=False)
    with Store.open(target) as store:
        store.add_result(make_result(candidates=2, samples=2), "lena")
        store.record_verdict("bob", "1", "approve", "looks sad")
        store.record_verdict("carl", "1/1", "reject")
    return str(target)


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    assert main(list(argv)) == 0
    return capsys.readouterr().out


def _row(out: str, cid: int) -> str:
    return next(line for line in out.splitlines()[1:] if line.split()[0] == str(cid))


def test_a_reviewer_sees_no_status_before_judging(db: str, capsys: pytest.CaptureFixture[str]) -> None:
    out = run(capsys, "review", "list", "--db", db, "--reviewer", "anna")
    assert _row(out, 1).endswith(f"  -   -   -  {HIDDEN}") and "approved" not in out
    assert run(capsys, "review", "list", "--status", "approved", "--db", db, "--reviewer", "anna") == "no candidates with status approved\n"
    run(capsys, "review", "approve", "1/1", "--db", db, "--reviewer", "anna")
    assert HIDDEN in _row(run(capsys, "review", "list", "--db", db, "--reviewer", "anna"), 1)  # 1/2 not yet
    run(capsys, "review", "reject", "1/2", "--db", db, "--reviewer", "anna")
    out = run(capsys, "review", "list", "--db", db, "--reviewer", "anna")
    assert _row(out, 1).split()[-4:] == ["1", "0", "0", "approved"]  # bob's approval of the whole
    assert HIDDEN in _row(out, 2)


def test_show_hides_others_verdicts_until_the_reviewer_has_judged(db: str, capsys: pytest.CaptureFixture[str]) -> None:
    out = run(capsys, "review", "show", "1", "--db", db, "--reviewer", "anna")
    assert f"status: {HIDDEN}" in out and "bob" not in out and "carl" not in out and "looks sad" not in out
    assert f"sample 1/1: seed 0, {HIDDEN}" in out
    assert "no verdicts of yours yet" in out
    assert "others' verdicts on 1, 1/1, 1/2 stay hidden until you judge them" in out
    run(capsys, "review", "skip", "1/1", "--db", db, "--reviewer", "anna")
    out = run(capsys, "review", "show", "1", "--db", db, "--reviewer", "anna")
    assert "carl" in out and "sample 1/1: seed 0, rejected" in out  # the sample: judged, revealed
    assert "bob" not in out and f"status: {HIDDEN}" in out and f"sample 1/2: seed 1, {HIDDEN}" in out
    out = run(capsys, "review", "show", "1", "--db", db, "--reviewer", "lena", "--all")
    assert "bob" in out and "looks sad" in out and "status: approved" in out
    with Store.open(db) as store:  # the lead's view is on the record (a file: under the name given)
        assert [(v.reviewer, v.shown) for v in store.lead_views()] == (
            [("lena", True)] if store.engine == "sqlite" else [])


def test_the_environments_reviewer_is_held_to_the_rule_and_nobody_named_is_the_role(
        db: str, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    if db.startswith("postgresql"):  # the superuser's role, no reviewer: the overview
        assert "approved" in _row(run(capsys, "review", "list", "--db", db), 1)
        history = run(capsys, "review", "history", "--db", db)
        assert "bob" in history and "carl" in history
    else:  # a file: nobody to fall back on, so it asks whose view
        for argv in (("review", "list"), ("review", "history"), ("export", "-o", "unused")):
            assert main([*argv, "--db", db]) == 2
            assert "whose view is this? --reviewer NAME" in capsys.readouterr().err
    monkeypatch.setenv("FAPREVIEW_REVIEWER", "anna")
    assert HIDDEN in _row(run(capsys, "review", "list", "--db", db), 1)
    assert run(capsys, "review", "history", "--db", db) == "no verdicts\n"
    if not db.startswith("postgresql"):  # on a file the lead is who stored the first request
        assert main(["review", "list", "--db", db, "--all"]) == 2
        err = capsys.readouterr().err
        assert "(lena), and anna is not" in err and err.count("\n") == 1
        monkeypatch.setenv("FAPREVIEW_REVIEWER", "lena")
    assert "approved" in _row(run(capsys, "review", "list", "--db", db, "--all"), 1)


def test_todo_is_a_reviewers_own_queue_and_hides_what_they_have_not_judged(
        db: str, capsys: pytest.CaptureFixture[str]) -> None:
    out = run(capsys, "review", "list", "--todo", "--db", db, "--reviewer", "dora")
    assert [line.split()[0] for line in out.splitlines()[1:]] == ["1", "2"]
    assert all(HIDDEN in line for line in out.splitlines()[1:])


def test_undo_says_nothing_of_a_status_the_reviewer_no_longer_judges(db: str, capsys: pytest.CaptureFixture[str]) -> None:
    run(capsys, "review", "approve", "2/1", "--db", db, "--reviewer", "anna")
    main(["review", "undo", "--db", db, "--reviewer", "anna"])
    out = capsys.readouterr().out
    assert "anna's verdict on 2/1 is now none" in out and HIDDEN in out
