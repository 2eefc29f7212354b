"""Issue #13, the store's part: bad input never gets in, and nothing stored blocks the rest. Each
refusal is one line on stderr with exit status 2; what an earlier fapreview stored beyond today's
bounds stays readable, is shown with a note, and is left out of an export with a warning that
names it. On both engines unless a test is about files."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from review_helpers import PYTHON, make_result, raw_connection, snapshot
from fapreview.cli.main import main
from fapreview.core.review_terms import MAX_ID
from fapreview.review.store import Store

HUGE = "99999999999999999999"  # > 2^63


def refused(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    """The one line a refused command prints (exit 2, nothing else on stderr)."""
    assert main(list(argv)) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("fapreview: error: "), err
    return err[0]


def ran(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[str, str]:
    assert main(list(argv)) == 0
    captured = capsys.readouterr()
    return captured.out, captured.err


def raw(store: Store, sql: str, args: tuple = ()) -> None:
    """One statement behind the store's back, as an earlier fapreview (or a hand) wrote rows."""
    conn = raw_connection(store)
    try:
        conn.execute(sql if store.engine == "sqlite" else sql.replace("?", "%s"), args)
    finally:
        conn.close()


@pytest.fixture
def db(store: Store) -> str:
    """A review with one request of 3 candidates x 2 samples, by anna; its location."""
    store.add_result(make_result(candidates=3, samples=2), "anna")
    return str(store.location)


# ------------------------------------------------------------------------------- 6. ids


@pytest.mark.parametrize("argv", [
    ("review", "approve", HUGE), ("review", "approve", f"1/{HUGE}"), ("review", "history", HUGE),
    ("review", "show", HUGE), ("review", "list", "--request", HUGE),
    ("review", "list", "--request", str(MAX_ID + 1)),
])
def test_ids_beyond_64_bits_are_one_line(capsys, db, argv) -> None:
    line = refused(capsys, *argv, "--db", db, "--reviewer", "anna")
    assert "ids are whole numbers from 0 to 9223372036854775807" in line \
        or "samples are counted from 1 to 9223372036854775808 (2^63)" in line, line


def test_the_largest_id_is_no_candidate_but_no_error(capsys, db) -> None:
    assert f"there is no candidate {MAX_ID} in" in refused(capsys, "review", "approve",
                                                           str(MAX_ID), "--db", db)


# ------------------------------------------------------------------------- 7. seconds


@pytest.mark.parametrize("seconds", ["inf", "-inf", "nan", "-1", "86401", "1e300"])
def test_time_spent_must_be_finite_and_at_most_a_day(capsys, db, store, seconds) -> None:
    line = refused(capsys, "review", "approve", "1", "--seconds", seconds, "--db", db,
                   "--reviewer", "anna")
    assert "the time spent must be 0 seconds or more and at most a day (86400 s)" in line
    assert store.history() == []


def test_a_stored_time_that_is_not_finite_never_blocks_the_export(capsys, db, store,
                                                                  tmp_path) -> None:
    store.record_verdict("anna", "2", "approve", seconds=3.0)
    # as the earlier fapreview stored `review approve 1 --seconds inf`
    raw(store, "INSERT INTO verdicts (reviewer_id, candidate_id, action, verdict, seconds, created,"
               " uuid) VALUES (1, 1, 'verdict', 'approve', ?, '2026-01-01T00:00:00.000Z', ?)",
        (float("inf"), "6f1c1c4e-1111-4f00-8000-000000000001"))
    out, err = ran(capsys, "export", "--all", "-o", str(tmp_path / "out"), "--db", db)
    assert "exported 2 approved profiles" in out
    assert err.count("\n") == 1 and "verdict #2 (anna approve 1) has a time spent of inf s" in err
    data = json.loads((tmp_path / "out" / "profiles.json").read_text())
    times = {p["provenance"]["candidate"]["store_id"]: [v["seconds"] for v in p["review"]["verdicts"]]
             for p in data["profiles"]}
    assert times == {1: [None], 2: [3.0]}  # the verdict kept, only its clock dropped
    out, _ = ran(capsys, "review", "history", "--all", "--db", db)
    assert "approve (inf s)" in out  # the log itself is never changed


# ------------------------------------------------------------------------ 15. reviewers


def test_an_empty_reviewer_is_refused_not_replaced_by_the_login(capsys, db, store) -> None:
    assert "--reviewer is empty" in refused(capsys, "review", "approve", "1", "--reviewer", "",
                                            "--db", db)
    assert "--reviewer is empty" in refused(capsys, "review", "undo", "--reviewer", "  ",
                                            "--db", db)
    assert store.history() == []


def test_names_differing_only_by_case_are_one_reviewer(capsys, db, store) -> None:
    ran(capsys, "review", "approve", "1", "--reviewer", "Alice", "--db", db)
    out, err = ran(capsys, "review", "reject", "1", "--reviewer", "alice", "--db", db)
    assert "the reviewer 'alice' is the stored reviewer 'Alice'" in err
    assert "Alice rejects 1" in out and "replacing #1" in out  # her verdict, changed
    assert store.reviewers() == ["Alice", "anna"]
    assert store.ensure_reviewer("ALICE ") == "Alice"
    assert [v.reviewer for v in store.history(reviewer="aLiCe")] == ["Alice", "Alice"]


def test_a_database_holding_both_spellings_stays_readable(capsys, db, store, tmp_path) -> None:
    store.record_verdict("anna", "1", "approve")
    raw(store, "INSERT INTO reviewers (name, created) VALUES ('ANNA', '2026-01-01T00:00:00.000Z')")
    out = subprocess.run([PYTHON, "-m", "fapreview", "db", "check", "--db", db],
                         capture_output=True, text=True, timeout=60).stdout
    assert "note: the reviewers ANNA and anna differ only by case" in out and "integrity: ok" in out
    assert "matches 2 stored reviewers that differ only by case (ANNA, anna)" in refused(
        capsys, "review", "approve", "2", "--reviewer", "Anna", "--db", db)
    ran(capsys, "review", "approve", "2", "--reviewer", "ANNA", "--db", db)  # exact: fine
    assert [(v.reviewer, str(v.target)) for v in store.history()] == [("anna", "1"), ("ANNA", "2")]
    assert "exported 2 approved profiles" in ran(capsys, "export", "--all", "-o", str(tmp_path / "o"),
                                                 "--db", db)[0]


# --------------------------------------------------------------------- 16. sample ids


def test_a_sample_the_candidate_does_not_have_is_the_same_refusal_everywhere(capsys, db) -> None:
    said = {refused(capsys, "review", cmd, "1/99", "--db", db, "--reviewer", "anna")
            for cmd in ("show", "approve", "history")}
    assert said == {"fapreview: error: candidate 1 has no sample 99 (it has 2: 1/1..1/2)"}


# ------------------------------------------------------------------ stored, out of bounds


def test_a_stored_request_beyond_todays_bounds_reads_shows_and_exports(capsys, db, store,
                                                                        tmp_path) -> None:
    stored = store.result(1).request.as_dict()
    stored["options"]["length_factor"] = 20  # the core refuses more than 10 today
    raw(store, "UPDATE requests SET request = ? WHERE id = 1", (json.dumps(stored),))
    out, _ = ran(capsys, "review", "show", "--all", "1", "--db", db)
    assert "note: request 1 is outside today's bounds (stored by an earlier fapreview): the " \
           "length factor must be a number more than 0 and at most 10, got 20" in out
    ran(capsys, "review", "approve", "1", "--db", db, "--reviewer", "anna")
    out, err = ran(capsys, "export", "--all", "-o", str(tmp_path / "out"), "--db", db)
    assert "exported 1 approved profiles" in out
    assert "request 1 is outside today's bounds" in err and "exported as stored" in err
    (profile,) = json.loads((tmp_path / "out" / "profiles.json").read_text())["profiles"]
    assert profile["provenance"]["options"]["length_factor"] == 20  # provenance as stored


def test_a_stored_range_beyond_the_bound_is_flagged_and_left_out(capsys, db, store,
                                                                 tmp_path) -> None:
    raw(store, "UPDATE candidates SET faps = ? WHERE id = 2", ('{"19":[-310,-111],"3":[161,9000]}',))
    out, _ = ran(capsys, "review", "show", "--all", "2", "--db", db)
    assert "[161, 9000]" in out
    assert "note: candidate 2 (fear1+sadness0) is outside today's bounds (stored by an earlier " \
           "fapreview): FAP 3 (open_jaw) = 9000 is more than 8 times" in out
    for cid in ("1", "2"):
        ran(capsys, "review", "approve", cid, "--db", db, "--reviewer", "anna")
    out, err = ran(capsys, "export", "--all", "-o", str(tmp_path / "out"), "--db", db)
    assert "exported 1 approved profiles" in out
    assert "warning: candidate 2 (fear1+sadness0) is approved but not exported: candidate 2" in err
    data = json.loads((tmp_path / "out" / "profiles.json").read_text())
    assert [p["provenance"]["candidate"]["store_id"] for p in data["profiles"]] == [1]


def test_a_column_the_cores_parser_refuses_is_one_unreadable_row(capsys, db, store,
                                                                 tmp_path) -> None:
    raw(store, "UPDATE candidates SET faps = ? WHERE id = 3", ('{"3":[0,10],"3":[0,500]}',))
    line = refused(capsys, "review", "show", "--all", "3", "--db", db)
    assert "the stored candidate 3 (fear2+sadness0) cannot be read" in line and "twice" in line
    for cid in ("1", "3"):
        ran(capsys, "review", "approve", cid, "--db", db, "--reviewer", "anna")
    out, err = ran(capsys, "export", "--all", "-o", str(tmp_path / "out"), "--db", db)
    assert "exported 1 approved profiles" in out
    assert "warning: candidate 3 (fear2+sadness0): the stored candidate 3" in err
    assert "it is not exported" in err


def test_review_add_warns_as_generate_does(capsys, db, tmp_path) -> None:
    lib = tmp_path / "lib.json"
    lib.write_text(json.dumps({"format": "fapreview-library", "profiles": [
        {"id": f"{a}-0", "archetype": a, "index": 0, "faps": {"3": [1700, 1800]},
         "provenance": {"source": "a test"}} for a in ("fear", "sadness")]}))
    _, err = ran(capsys, "review", "add", "depressed", "--library", str(lib), "--samples", "0",
                 "--db", db, "--reviewer", "anna")
    assert "fapreview: warning: candidate fear0+sadness0: FAP 3 (open_jaw)" in err
    assert "far outside" in err


# ------------------------------------------------------------------- export destinations


@pytest.mark.parametrize("engine", ["sqlite"], indirect=True)
def test_an_export_marker_is_read_by_the_cores_reader(capsys, db, store, tmp_path) -> None:
    """A profiles.json with a duplicate key is not fapreview's (json.loads let the later win)."""
    ran(capsys, "review", "approve", "1", "--db", db, "--reviewer", "anna")
    out = tmp_path / "out"
    out.mkdir()
    (out / "profiles.json").write_text('{"export": {"tool": "x"}, "export": {"tool": "fapreview"}}')
    before = snapshot(out)
    assert "holds files that are not a fapreview export" in refused(capsys, "export", "--all", "-o",
                                                                    str(out), "--db", db)
    assert snapshot(out) == before


def _mount_tmpfs(where: Path, *options: str) -> None:
    where.mkdir(exist_ok=True)
    subprocess.run(["mount", "-t", "tmpfs", "-o", ",".join(("size=4m", *options)), "tmpfs",
                    str(where)], check=True, capture_output=True)


@pytest.mark.parametrize("engine", ["sqlite"], indirect=True)
@pytest.mark.parametrize("parent_read_only", [False, True])
def test_an_empty_mount_point_is_filled_in_place(capsys, db, store, tmp_path,
                                                 parent_read_only) -> None:
    """Renaming a folder onto a mount point fails (EBUSY); so does making a sibling in a read-only
    parent: an empty folder is filled where it is."""
    ran(capsys, "review", "approve", "1", "--db", db, "--reviewer", "anna")
    parent = tmp_path / "parent"
    _mount_tmpfs(parent)
    out = parent / "out"
    try:
        _mount_tmpfs(out)
        if parent_read_only:
            subprocess.run(["mount", "-o", "remount,ro", str(parent)], check=True)
        ran(capsys, "export", "--all", "-o", str(out), "--db", db)
        assert sorted(p.name for p in out.iterdir()) == [
            "depressed_fear0+sadness0_sample1.fap", "depressed_fear0+sadness0_sample2.fap",
            "profiles.json", "summary.csv"]
        assert sorted(p.name for p in parent.iterdir()) == ["out"]
    finally:
        subprocess.run(["umount", str(out)], check=False)
        subprocess.run(["umount", str(parent)], check=False)


_FULL_IN_PLACE = r"""
import resource, signal, sys
from fapreview.review.store import Store
from fapreview.review.export import export
from fapreview.review.errors import ExportError
store = Store.open(sys.argv[1], readonly=True)
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
resource.setrlimit(resource.RLIMIT_FSIZE, (int(sys.argv[3]),) * 2)
try:
    export(store, sys.argv[2])
except ExportError as err:
    print(err)
    sys.exit(3)
"""


@pytest.mark.parametrize("engine", ["sqlite"], indirect=True)
def test_a_full_disk_leaves_an_empty_folder_empty(capsys, db, store, tmp_path) -> None:
    ran(capsys, "review", "approve", "1", "--db", db, "--reviewer", "anna")
    out = tmp_path / "empty"
    out.mkdir()
    done = subprocess.run([PYTHON, "-c", _FULL_IN_PLACE, db, str(out), "1500"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 3, done.stderr
    assert "no space left" in done.stdout and "nothing was written" in done.stdout
    assert list(out.iterdir()) == []  # no hidden part files either
    ran(capsys, "export", "--all", "-o", str(out), "--db", db)  # and it takes an export afterwards
    assert (out / "profiles.json").exists()


# ------------------------------------------------------------------------ 19. backups


@pytest.mark.parametrize("engine", ["sqlite", "postgresql"], indirect=True)
def test_a_backup_names_its_target_not_a_hidden_file(capsys, db, tmp_path) -> None:
    line = refused(capsys, "db", "backup", str(tmp_path / "missing" / "b.sqlite3"), "--db", db)
    assert line == (f"fapreview: error: cannot write the backup {tmp_path}/missing/b.sqlite3: the "
                    f"folder {tmp_path}/missing does not exist; create it, or choose another place")
    ro = tmp_path / "ro"
    _mount_tmpfs(ro, "ro")
    try:
        line = refused(capsys, "db", "backup", str(ro / "b.sqlite3"), "--db", db)
        assert line == (f"fapreview: error: cannot write the backup {ro}/b.sqlite3: the folder "
                        f"{ro} is read-only; choose a folder you may write")
    finally:
        subprocess.run(["umount", str(ro)], check=False)
    assert not (tmp_path / "missing").exists() and list(ro.iterdir()) == []


def test_a_render_cache_key_past_64_bits_is_one_refusal(store) -> None:
    """The same class through the API: a sample row id or a size no table can hold."""
    from fapreview.core.errors import UnknownTargetError
    from fapreview.review.errors import StoreError
    store.add_result(make_result(candidates=1, samples=1), "anna")
    png = b"\x89PNG\r\n\x1a\n" + b"0" * 8
    for sample, size, error, message in (
            (2**64, (16, 16), UnknownTargetError, "ids are whole numbers from 0 to"),
            ("1/1", (2**64, 16), StoreError, "a render size is whole numbers of pixels from 1")):
        with pytest.raises(error, match=message):
            store.cache_render(sample, "front", size, "head", png)
        with pytest.raises(error, match=message):
            store.cached_render(sample, "front", size, "head")


def test_a_name_differing_only_by_case_is_one_reviewer_in_revisions_and_studies(db, store) -> None:
    """Revisions, corrected library profiles, requests stored once and studies go through the
    store's one name rule too: "alice" is the stored "Alice", never a second reviewer."""
    from fapreview.cli.correction_words import parse_correction
    from fapreview.core.library import load_library

    store.record_verdict("Alice", "1/1", "approve")
    store.add_revision("alice", "1/1", parse_correction("jaw", ["3=100:200"]), samples=1, seed=1)
    sadness = next(p for p in load_library().all_profiles() if p.name == "sadness-0")
    store.correct_archetype("ALICE", sadness, parse_correction("droop", ["19=20:120"]))
    store.add_result_once(make_result("other", candidates=1, samples=1), "alice ")
    sid = store.studies.create("panel", "alice", ["1"], panel=["ALICE", "bob"], seed=3)
    assert store.studies.get(sid).panel == ("Alice", "bob")
    assert store.reviewers() == ["Alice", "anna"]  # no second Alice (bob: not until he answers)
