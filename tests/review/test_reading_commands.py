"""Every command that reads the review (``review list``, ``show``, ``history``, ``export``,
``study list``, ``status``, ``report``) reads as somebody: with nobody named, a file refuses (it
has no role to fall back on) and a server reads as the connecting role, which then sees exactly
what ``--reviewer`` that name shows on a file holding the same review; ``review undo`` undoes and
tells the status as the reviewer it records for. Both engines, the same words."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from owned_panel import Urls
from study_helpers import two_words
from fapreview.cli.main import main
from fapreview.review.store import Store

#: Each reading command, with what it needs (the study is lena's study 1 of the owned panel).
READERS = (("review", "list"), ("review", "show", "1"), ("review", "history"),
           ("review", "history", "1/1"), ("study", "list"), ("study", "status", "1"))


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(autouse=True)
def nobody_named(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("FAPREVIEW_REVIEWER", raising=False)


def _judged(open_as: dict[str, Store]) -> None:
    """alice approves 1/1 with a comment; bob rejects 2/1."""
    open_as["alice"].record_verdict("alice", "1/1", "approve", "sad enough")
    open_as["bob"].record_verdict("bob", "2/1", "reject")


@pytest.fixture
def file_review(tmp_path: Path) -> str:
    """The owned panel's review as a file: the same candidates, study and verdicts."""
    db = str(tmp_path / "r.sqlite3")
    with Store.open(db) as store:
        two_words(store)
        store.studies.create("pilot", "lena", ["1/1", "1/2", "2/1"], panel=["alice", "bob"], seed=3)
        _judged({"alice": store, "bob": store})
    return db


def _readings(capsys: pytest.CaptureFixture[str], db: str, *named: str,
              out: Path) -> list[tuple[int, str, str]]:
    said = [run(capsys, *argv, "--db", db, *named) for argv in READERS]
    said.append(run(capsys, "export", "-o", str(out / "export"), "--db", db, *named))
    said.append(run(capsys, "study", "report", "1", "-o", str(out / "report"), "--db", db, *named))
    def plain(text: str) -> str:  # the same review, made at another time, in another place
        return re.sub(r"\d{4}-\d\d-\d\dT[\d:.]+Z", "TIME", text.replace(db, "DB"))
    return [(code, plain(text), plain(err)) for code, text, err in said]


def test_nobody_named_on_a_file_is_refused_by_every_reading_command(
        file_review: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for code, out, err in _readings(capsys, file_review, out=tmp_path):
        assert (code, out) == (2, "") and err.count("\n") == 1
        assert "whose view is this? --reviewer NAME" in err
    assert not (tmp_path / "export").exists() and not (tmp_path / "report").exists()


def test_a_servers_role_reads_as_a_file_shows_that_reviewer(
        owned: Urls, file_review: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with Store.open(owned.alice) as alice, Store.open(owned.bob) as bob:
        _judged({"alice": alice, "bob": bob})
    on_server = _readings(capsys, owned.bob, out=tmp_path / "server")  # nobody named: the role
    on_file = _readings(capsys, file_review, "--reviewer", "bob", out=tmp_path / "file")
    assert on_server == on_file
    reviews = "".join(out for _, out, _ in on_server[:4])  # review list, show and history
    assert "alice" not in reviews and "sad enough" not in reviews  # 1/1: bob has not judged it
    assert "nothing is approved" in on_server[-2][2]  # alice's approval of 1/1 is not his to see
    report = on_server[-1]
    # an open study's (interim) report is the lead's only, however far bob has come
    assert report[0] == 2 and "study 1 is open: its interim report is the lead's, and bob reads" in report[2]


def test_undo_records_and_tells_as_the_reviewer(owned: Urls, file_review: str,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    with Store.open(owned.alice) as alice, Store.open(owned.bob) as bob:
        _judged({"alice": alice, "bob": bob})
    for db, named in ((owned.bob, ()), (file_review, ("--reviewer", "bob"))):
        code, out, _ = run(capsys, "review", "undo", "--db", db, *named)
        assert code == 0 and "undid" in out and "bob's verdict on 2/1 is now none" in out
        assert "hidden until you judge it" in out  # bob no longer judges 2/1: its status hides
