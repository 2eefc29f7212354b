"""The command line end to end, in process: review add/list/show/approve/undo, export, db check,
db backup; and the one-line errors (exit 2) for files the store refuses."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from review_helpers import sha256
from fapreview.cli.main import main
from fapreview.core.library import load_library
from fapreview.review.db import DEFAULT_NAME, default_db_path


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_headless_review_session(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                 monkeypatch: pytest.MonkeyPatch, target: Path | str) -> None:
    db = str(target)  # a new file, or a prepared server database
    monkeypatch.setenv("FAPREVIEW_REVIEWER", "anna")
    code, out, _ = run(capsys, "review", "add", "depressed", "--samples", "2", "--db", db)
    assert code == 0 and "request 1: depressed, 4 candidates" in out
    code, out, _ = run(capsys, "review", "add", "--ae", "0.4,-2.1", "--pair", "anger,disgust",
                       "--samples", "1", "--db", db, "--reviewer", "bob")
    assert code == 0 and "request 2" in out

    assert run(capsys, "review", "approve", "1", "-m", "convincing", "--seconds", "12", "--db", db)[0] == 0
    code, out, _ = run(capsys, "review", "reject", "1/1", "--db", db, "--reviewer", "bob")
    assert code == 0 and "bob rejects 1/1" in out and "now rejected" in out
    assert run(capsys, "review", "skip", "2", "--db", db)[0] == 0
    assert run(capsys, "review", "approve", "5", "--db", db)[0] == 0

    code, out, _ = run(capsys, "review", "list", "--status", "approved", "--db", db)
    lines = out.splitlines()
    assert code == 0 and [line.split()[0] for line in lines[1:]] == ["1", "5"]
    assert "approved (1/2 samples approved)" in lines[1]
    code, out, _ = run(capsys, "review", "list", "--todo", "--db", db)
    assert [line.split()[0] for line in out.splitlines()[1:]] == ["3", "4", "6", "7", "8"]

    code, out, _ = run(capsys, "review", "show", "1", "--db", db)
    assert code == 0 and "open_jaw" in out and "'convincing'" in out and "sample 1/1" in out

    code, out, _ = run(capsys, "review", "undo", "--db", db)
    assert code == 0 and "undid #4" in out and "on 5 is now none" in out
    code, out, _ = run(capsys, "review", "history", "--mine", "--db", db)
    assert code == 0 and len(out.splitlines()) == 4

    code, out, _ = run(capsys, "export", "-o", str(tmp_path / "out"), "--db", db)
    assert code == 0 and "exported 1 approved profiles and 1 static .fap files" in out
    assert [p.name for p in load_library(tmp_path / "out" / "profiles.json").all_profiles()] == ["depressed-0"]
    first = sha256(tmp_path / "out" / "profiles.json")
    assert run(capsys, "export", "-o", str(tmp_path / "out"), "--db", db)[0] == 0
    assert sha256(tmp_path / "out" / "profiles.json") == first
    code, out, err = run(capsys, "export", "-o", str(tmp_path / "none"), "--policy", "at-least-2", "--db", db)
    assert code == 2 and "nothing is approved under the at-least-2 policy" in err

    code, out, _ = run(capsys, "db", "check", "--db", db)
    assert code == 0 and "integrity: ok" in out and "5 verdicts" in out
    code, out, _ = run(capsys, "db", "backup", str(tmp_path / "copy.sqlite3"), "--db", db)
    assert code == 0
    code, out, _ = run(capsys, "db", "check", "--db", str(tmp_path / "copy.sqlite3"))
    assert code == 0 and "5 verdicts" in out


def test_errors_are_one_line_and_leave_files_alone(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    notes = tmp_path / "notes.txt"
    notes.write_text(json.dumps({"not": "a database"}))
    before = sha256(notes)
    for argv in (["review", "list"], ["review", "approve", "1"], ["db", "check"], ["export", "-o", str(tmp_path / "o")]):
        code, out, err = run(capsys, *argv, "--db", str(notes), "--reviewer", "anna")
        assert code == 2 and err.count("\n") == 1
        assert err.startswith(f"fapreview: error: {notes} is not a fapreview database")
    assert sha256(notes) == before and sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]
    db = str(tmp_path / "r.sqlite3")
    code, _, err = run(capsys, "review", "approve", "7", "--db", db, "--reviewer", "anna")
    assert code == 2 and "there is no candidate 7" in err
    code, _, err = run(capsys, "review", "list", "--policy", "most", "--db", db)
    assert code == 2 and "unknown approval policy 'most'" in err


def test_default_db_path(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("FAPREVIEW_DB", str(tmp_path / "x.sqlite3"))
    assert default_db_path() == tmp_path / "x.sqlite3"
    monkeypatch.delenv("FAPREVIEW_DB")
    checkout = Path(__file__).resolve().parents[2]
    assert default_db_path() == checkout / "db" / DEFAULT_NAME


def test_review_add_records_the_pair_draws(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from fapreview.review.store import Store
    db = str(tmp_path / "r.sqlite3")
    assert run(capsys, "review", "add", "depressed", "--samples", "2", "--db", db,
               "--reviewer", "anna")[0] == 0
    assert run(capsys, "review", "add", "depressed", "--samples", "2", "--db", db,
               "--reviewer", "anna", "--pair-draws", "independent")[0] == 0
    with Store.open(db, readonly=True) as store:
        draws = [store.result(rid).request.options.pair_draws for rid in (1, 2)]
    assert draws == ["paired", "independent"]
    assert "pair_draws=paired" in run(capsys, "review", "show", "1", "--db", db, "--reviewer", "anna")[1]
