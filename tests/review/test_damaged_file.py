"""Issue #13: a damaged SQLite file. ``db check`` lists what is damaged (SQLite's integrity_check,
the tables that cannot be read whole) and says what to do, instead of sending the reader back to
itself; every other command points to ``db check``; ``db copy --salvage`` copies what can still be
read into a new file that passes its check. The damaged file itself is never written."""

from __future__ import annotations

import sqlite3
from collections.abc import Callable
from pathlib import Path

import pytest

from review_helpers import make_result, sha256
from fapreview.cli.main import main
from fapreview.review.store import Store

ON_A_FILE = pytest.mark.parametrize("engine", ["sqlite"], indirect=True)  # about files


def _damaged(store: Store, more: Callable[[Store], None] | None = None) -> Path:
    """The store's file with one leaf page of ``candidates`` overwritten, as by a bad disk
    (``more`` adds to the review before)."""
    store.add_result(make_result(candidates=40, samples=2), "anna")
    for cid in (1, 2, 40):
        store.record_verdict("anna", str(cid), "approve")
    store.record_verdict("anna", "40", "reject")  # supersedes the approval of 40
    if more is not None:
        more(store)
    path = store.path
    assert path is not None  # a file
    store.close()
    conn = sqlite3.connect(path)
    conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    leaves = [p for (p,) in conn.execute(
        "SELECT pageno FROM dbstat WHERE name = 'candidates' AND pagetype = 'leaf' ORDER BY pageno")]
    page_size = conn.execute("PRAGMA page_size").fetchone()[0]
    conn.close()
    assert len(leaves) >= 3
    with open(path, "r+b") as fh:  # the second leaf: some candidates before and after survive
        fh.seek((leaves[1] - 1) * page_size)
        fh.write(b"\x0d\xff\xff\xff\xff\xff\xff\xff")
    return path


@ON_A_FILE
def test_db_check_lists_the_damage_and_what_to_do(store, capsys) -> None:
    path = _damaged(store)
    before = sha256(path)
    assert main(["db", "check", "--db", str(path)]) == 1
    out = capsys.readouterr().out
    assert "integrity:" in out and "problems" in out
    assert "damaged page: database disk image is malformed" in out
    assert "tables that cannot be read whole: candidates" in out
    assert f"what to do: restore {path} from a backup" in out
    assert f"`fapreview db copy --salvage {path} NEW.sqlite3`" in out
    assert "run `fapreview db check`" not in out  # not circular
    unreadable = _unreadable(path, capsys)
    assert 0 < len(unreadable) < 38 and not {1, 2, 40} & set(unreadable)
    assert sha256(path) == before


def _unreadable(path: Path, capsys) -> list[int]:
    """The candidates that `review show` cannot read, each refused with one line pointing to
    `db check`."""
    out = []
    for cid in range(1, 41):
        if main(["review", "show", str(cid), "--db", str(path), "--reviewer", "anna"]) != 0:
            err = capsys.readouterr().err
            assert err.count("\n") == 1
            assert f"`fapreview db check --db {path}` lists what is damaged" in err
            out.append(cid)
    capsys.readouterr()
    return out


@ON_A_FILE
def test_salvage_copies_what_can_still_be_read(store, capsys, tmp_path) -> None:
    path = _damaged(store)
    unreadable = _unreadable(path, capsys)
    new = tmp_path / "saved.sqlite3"
    assert main(["db", "copy", "--salvage", str(path), str(new)]) == 0
    out = capsys.readouterr().out
    with Store.open(new, readonly=True) as saved:
        assert saved.check().ok
        ids = [r.id for r in saved.candidates()]
        assert ids == [i for i in range(1, 41) if i not in unreadable]
        lost = len(unreadable)
        assert f"lost: {lost} candidates, {2 * lost} samples" in out
        expected = {"1": "approve", "40": "reject", **({"2": "approve"} if 2 in ids else {})}
        assert {str(v.target): v.verdict for v in saved.history()} == expected
        assert saved.candidate(40).row.status == "rejected"


@ON_A_FILE
def test_salvage_keeps_revisions_and_studies_whole(store, capsys, tmp_path) -> None:
    """The tables of later migrations are salvaged too, with the references their schema
    declares: a study's panel (a table without ids) is kept, and a revision or a trial of a lost
    candidate is lost with it rather than failing the copy's check."""
    from fapreview.cli.correction_words import parse_correction

    def more(s: Store) -> None:
        for cid in range(1, 41, 3):
            s.add_revision("bob", f"{cid}/1", parse_correction("jaw", ["3=100:200"]), samples=1,
                           seed=cid)
        sid = s.studies.create("panel", "anna", [f"{c}/1" for c in range(1, 41, 4)],
                               panel=["anna", "bob"], seed=3)
        s.studies.answer(sid, 1, "bob", label="none of these", intensity=2, confidence=2)

    path = _damaged(store, more)
    unreadable = set(_unreadable(path, capsys))
    new = tmp_path / "saved.sqlite3"
    assert main(["db", "copy", "--salvage", str(path), str(new)]) == 0
    capsys.readouterr()
    with Store.open(new, readonly=True) as saved:
        assert saved.check().ok
        counts = saved.check().counts
        assert counts["study_panel"] == 2 and counts["studies"] == 1
        trials = saved.db.read(lambda tx: tx.execute(
            "SELECT candidate_id FROM study_trials").fetchall())
        assert trials and not {c for (c,) in trials} & unreadable
        parents = saved.db.read(lambda tx: tx.execute(
            "SELECT parent_id FROM revisions").fetchall())
        assert parents and not {p for (p,) in parents} & unreadable


def test_salvage_refuses_a_server(capsys) -> None:
    assert main(["db", "copy", "--salvage", "postgresql://a@/b?host=/nowhere", "x.sqlite3"]) == 2
    assert "--salvage reads a damaged SQLite file" in capsys.readouterr().err


@ON_A_FILE
def test_the_damage_check_reads_every_table_the_migrations_made(store) -> None:
    """Which tables cannot be read whole is asked of every table the file's schema holds, the
    later migrations' (revisions, studies) included: no list kept by hand falls behind."""
    from fapreview.review.engine.sqlite_check import tables
    from fapreview.review.store import TABLES

    conn = sqlite3.connect(store.path)
    try:
        assert set(TABLES) | {"current_verdicts", "tallies"} <= set(tables(conn))
    finally:
        conn.close()


def test_the_damage_check_of_a_file_sqlite_cannot_open_says_so(tmp_path) -> None:
    """The error path of ``db check`` when SQLite cannot even open the file read-only (it went
    away, or it is a folder): one problem that says so, and no table named, since none could be
    read to know them (it once raised NameError on a list that had been removed)."""
    from fapreview.review.engine.sqlite_check import file_damage

    for path in (tmp_path / "gone.sqlite3", tmp_path):
        problems, damaged = file_damage(path)
        assert len(problems) == 1 and problems[0].startswith("SQLite cannot open it: ")
        assert damaged == []
