"""Who the command line reads and records as: on a server the connecting role (not the login
name), never another reviewer; ``export`` as a reviewer writes only what they may see; ``--all``
is the lead's view, recorded, and a lead's role's only; the owner's connection records under no
name. On a file, nobody named is refused for a reading command, and a reviewer named gets their
own view, as on a server."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from owned_panel import Urls
from study_helpers import two_words
from fapreview.cli.main import main
from fapreview.review.store import Store


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def exported(folder: Path) -> list[int]:
    data = json.loads((folder / "profiles.json").read_text())
    return sorted({p["provenance"]["candidate"]["store_id"] for p in data["profiles"]})


def _status(out: str, cid: int) -> str:
    line = next(line for line in out.splitlines()[1:] if line.split()[0] == str(cid))
    return line.split("  ")[-1]


@pytest.fixture(autouse=True)
def nobody_named(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("FAPREVIEW_REVIEWER", raising=False)


def test_on_a_server_the_command_line_reads_as_the_role(owned: Urls, tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    with Store.open(owned.alice) as alice:  # alice approves both; bob judges candidate 2 only
        alice.record_verdict("alice", "1", "approve")
        alice.record_verdict("alice", "2", "approve")
    assert run(capsys, "review", "approve", "2", "--db", owned.bob)[0] == 0  # recorded as bob
    code, out, _ = run(capsys, "review", "list", "--db", owned.bob)
    assert code == 0 and "hidden" in _status(out, 1) and _status(out, 2).startswith("approved")
    code, _, err = run(capsys, "review", "list", "--db", owned.bob, "--reviewer", "alice")
    assert code == 2 and "reads the review as bob only, not as alice" in err
    assert run(capsys, "export", "-o", str(tmp_path / "bob"), "--db", owned.bob)[0] == 0
    assert exported(tmp_path / "bob") == [2]  # not alice's approval of 1, which bob has not judged
    code, _, err = run(capsys, "export", "-o", str(tmp_path / "all"), "--db", owned.bob, "--all")
    assert code == 2 and "only a lead of the panel reads everything" in err
    assert not (tmp_path / "all").exists()
    code, _, err = run(capsys, "db", "backup", str(tmp_path / "bob.sqlite3"), "--db", owned.bob)
    assert code == 2 and "a copy of the whole review is the lead's or the owner's" in err
    assert not (tmp_path / "bob.sqlite3").exists()
    assert run(capsys, "export", "-o", str(tmp_path / "lead"), "--db", owned.lena, "--all")[0] == 0
    assert exported(tmp_path / "lead") == [1, 2]
    with Store.open(owned.admin) as admin:
        assert [(v.reviewer, v.shown) for v in admin.lead_views()] == [("lena", True)]
        assert [(v.reviewer, str(v.target)) for v in admin.history()] == [
            ("alice", "1"), ("alice", "2"), ("bob", "2")]


def test_the_owners_connection_records_under_no_name(owned: Urls,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    for name in ("bob", "ghost"):  # the issue's `review reject 2 --reviewer bob` as the owner
        code, _, err = run(capsys, "review", "reject", "2", "--reviewer", name, "--db", owned.keeper)
        assert code == 2 and err.count("\n") == 1 and "refused" in err
    code, out, _ = run(capsys, "review", "list", "--db", owned.keeper)  # it reads everything
    assert code == 0 and "hidden" not in out
    with Store.open(owned.admin) as admin:
        assert admin.history() == [] and "ghost" not in admin.reviewers()


def test_on_a_file_a_reviewer_named_gets_their_view_and_nobody_named_is_refused(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    db = str(tmp_path / "r.sqlite3")
    with Store.open(db) as store:
        two_words(store)
        store.record_verdict("alice", "1", "approve")
        store.record_verdict("alice", "2", "approve")
        store.record_verdict("bob", "2", "approve")
    for argv in (("review", "list"), ("export", "-o", str(tmp_path / "x")),
                 ("study", "list")):
        code, _, err = run(capsys, *argv, "--db", db)
        assert code == 2 and "whose view is this? --reviewer NAME" in err
    assert run(capsys, "export", "-o", str(tmp_path / "bob"), "--db", db, "--reviewer", "bob")[0] == 0
    assert exported(tmp_path / "bob") == [2]
    assert run(capsys, "export", "-o", str(tmp_path / "lead"), "--db", db, "--all",
               "--reviewer", "lena")[0] == 0
    assert exported(tmp_path / "lead") == [1, 2]
    with Store.open(db) as store:
        assert [(v.reviewer, v.shown) for v in store.lead_views()] == [("lena", True)]
