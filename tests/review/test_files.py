"""Files that are not (or not yet, or no longer) a usable fapreview database: each gets a clear
message and is left byte-for-byte as it was. And the migration path from an older schema."""

from __future__ import annotations

import json
import os
import shutil
import sqlite3
import subprocess
import tempfile
from pathlib import Path

import pytest

from review_helpers import PYTHON, make_result, sha256, snapshot
from fapreview.review.engine.sqlite import Database
from fapreview.review.engine.sqlite_file import APPLICATION_ID
from fapreview.review.schema import LATEST_VERSION, MIGRATIONS, Migration
from fapreview.review.errors import NotAStoreError, SchemaTooNewError, StoreError
from fapreview.review.store import Store


def _real_db(path: Path, candidates: int = 30) -> Path:
    with Store.open(path) as s:
        s.add_result(make_result(candidates=candidates, samples=4), "anna")
        s.record_verdict("anna", "1", "approve")
    return path


def _refused(path: Path, error: type[Exception], match: str) -> None:
    """Opening ``path`` either way fails with ``error``; the folder is exactly as before."""
    before = snapshot(path.parent)
    for readonly in (False, True):
        with pytest.raises(error, match=match):
            Store.open(path, readonly=readonly)
    assert snapshot(path.parent) == before


def test_not_an_sqlite_file(tmp_path: Path) -> None:
    text = tmp_path / "notes.sqlite3"
    text.write_text("these are my notes, not a database\n" * 10)
    _refused(text, NotAStoreError, "not a fapreview database .it is not an SQLite file")


def test_another_programs_sqlite_database(tmp_path: Path) -> None:
    other = tmp_path / "other.sqlite3"
    conn = sqlite3.connect(other)
    conn.execute("CREATE TABLE contacts (name TEXT)")
    conn.commit()
    conn.close()
    _refused(other, NotAStoreError, "SQLite database of another program")


def test_empty_file(tmp_path: Path) -> None:
    empty = tmp_path / "empty.sqlite3"
    empty.touch()
    _refused(empty, NotAStoreError, "empty file")


@pytest.mark.parametrize("keep", [0.5, 0.99, 60 / 4096])
def test_truncated_file(tmp_path: Path, keep: float) -> None:
    path = _real_db(tmp_path / "reviews.sqlite3")
    data = path.read_bytes()
    assert len(data) > 8 * 4096
    path.write_bytes(data[: max(int(len(data) * keep), 60)])
    _refused(path, NotAStoreError, "truncated")


def test_a_folder_is_not_a_database(tmp_path: Path) -> None:
    with pytest.raises(NotAStoreError, match="is a folder"):
        Store.open(tmp_path)


def test_newer_schema_is_refused(tmp_path: Path) -> None:
    path = _real_db(tmp_path / "reviews.sqlite3")
    conn = sqlite3.connect(path)
    conn.execute(f"PRAGMA user_version = {LATEST_VERSION + 1}")
    conn.close()
    _refused(path, SchemaTooNewError, f"schema version {LATEST_VERSION + 1}, newer than this fapreview")


def test_newer_schema_hidden_in_a_crash_left_wal_is_refused(tmp_path: Path) -> None:
    """A program that died before checkpointing leaves the new version in the -wal file only: the
    header still says the old one. The check must see the WAL and still not write the file."""
    live = _real_db(tmp_path / "live.sqlite3")
    conn = sqlite3.connect(live, isolation_level=None)
    conn.execute("PRAGMA wal_autocheckpoint = 0")
    conn.execute(f"PRAGMA user_version = {LATEST_VERSION + 5}")
    crashed = tmp_path / "crashed"
    crashed.mkdir()
    shutil.copy(live, crashed / "reviews.sqlite3")
    shutil.copy(f"{live}-wal", crashed / "reviews.sqlite3-wal")
    conn.close()
    path = crashed / "reviews.sqlite3"
    assert int.from_bytes(path.read_bytes()[60:64], "big") == LATEST_VERSION  # the stale header
    db_hash, wal_hash = sha256(path), sha256(Path(f"{path}-wal"))
    for readonly in (False, True):
        with pytest.raises(SchemaTooNewError, match="newer"):
            Store.open(path, readonly=readonly)
    assert sha256(path) == db_hash and sha256(Path(f"{path}-wal")) == wal_hash


# --------------------------------------------------------------------------- read-only files

_READONLY_PROBE = r"""
import json, os, sys
from fapreview.review.store import Store
from fapreview.review.errors import StoreError
from fapreview.cli.main import main
path = sys.argv[1]
if len(sys.argv) > 2:  # running as root: drop to nobody, for whom the file really is read-only
    os.setgid(65534); os.setuid(65534)
out = {}
try:
    Store.open(path).record_verdict("anna", "1", "reject")
    out["write"] = "no error"
except StoreError as err:
    out["write"] = f"{type(err).__name__}: {err}"
with Store.open(path, readonly=True) as s:
    out["statuses"] = [c.status for c in s.candidates()]
print(json.dumps(out))
"""


@pytest.mark.parametrize("folder_writable", [False, True])
def test_read_only_file(folder_writable: bool) -> None:
    """As root, permission bits do not stop writes, so the probe runs as user nobody."""
    folder = Path(tempfile.mkdtemp(prefix="fapreview-ro-", dir="/tmp"))
    try:
        path = _real_db(folder / "reviews.sqlite3", candidates=2)
        path.chmod(0o444)
        folder.chmod(0o777 if folder_writable else 0o555)
        before = sha256(path)
        args = [PYTHON, "-c", _READONLY_PROBE, str(path)] + (["drop"] if os.geteuid() == 0 else [])
        done = subprocess.run(args, capture_output=True, text=True, timeout=60,
                              cwd=Path(__file__).parents[2])
        assert done.returncode == 0, done.stderr
        out = json.loads(done.stdout)
        assert out["write"].startswith("ReadOnlyStoreError: ")
        assert "read-only" in out["write"] and "reading commands" in out["write"]
        assert out["statuses"] == ["approved", "pending"]
        assert sha256(path) == before
    finally:
        folder.chmod(0o755)
        shutil.rmtree(folder)


# -------------------------------------------------------------------------------- migrations


def _v1_database(path: Path) -> None:
    """A database as schema 1 left it, filled through schema 1's tables only."""
    Database.open(path, migrations=MIGRATIONS[:1]).close()
    conn = sqlite3.connect(path, isolation_level=None)
    assert conn.execute("PRAGMA user_version").fetchone()[0] == 1
    conn.executescript("""
        BEGIN;
        INSERT INTO reviewers (id, name, created) VALUES (1, 'anna', '2026-01-01T00:00:00.000Z');
        INSERT INTO requests (id, created, created_by, term, options, request)
            VALUES (1, '2026-01-01T00:00:00.000Z', 1, 'depressed', '{}', '{"term":"depressed"}');
        INSERT INTO candidates (id, request_id, key, pair_a1, pair_a2, k, l, faps, trace)
            VALUES (1, 1, 'fear0+sadness0', 'fear', 'sadness', 0, 0, '{"3":[160,230]}', '{}');
        INSERT INTO samples (id, candidate_id, idx, seed, fap_values) VALUES (1, 1, 0, 5, '{"3":190}');
        INSERT INTO verdicts (reviewer_id, candidate_id, action, verdict, created)
            VALUES (1, 1, 'verdict', 'approve', '2026-01-01T00:00:01.000Z');
        COMMIT;
    """)
    conn.close()


def test_an_older_schema_is_migrated_and_keeps_its_data(db_path: Path) -> None:
    _v1_database(db_path)
    with Store.open(db_path) as store:
        assert store.db.schema_version == LATEST_VERSION
        assert store.status("1") == "approved"
        assert store.history()[0].created == "2026-01-01T00:00:01.000Z"
        store.cache_render("1/1", "front", (64, 64), "head", b"\x89PNG\r\n\x1a\nxx")  # table of v2
        conn = sqlite3.connect(db_path)
        steps = conn.execute("SELECT version, name FROM migrations ORDER BY version").fetchall()
        conn.close()
        assert steps == [(m.version, m.name) for m in MIGRATIONS]
        assert store.check().ok


def test_a_reading_command_migrates_a_writable_old_file(db_path: Path) -> None:
    _v1_database(db_path)
    with Store.open(db_path, readonly=True) as store:
        assert store.db.readonly and store.db.schema_version == LATEST_VERSION


def test_a_failed_migration_leaves_the_previous_version(db_path: Path) -> None:
    _v1_database(db_path)
    broken = MIGRATIONS[:1] + (Migration(2, "broken", "CREATE TABLE half (a);\nINSERT INTO nowhere VALUES (1);\n"),)
    with pytest.raises(StoreError, match="migration to schema 2 .broken. failed.*previous version"):
        Database.open(db_path, migrations=broken)
    conn = sqlite3.connect(db_path)
    assert conn.execute("PRAGMA user_version").fetchone()[0] == 1
    assert conn.execute("SELECT count(*) FROM sqlite_master WHERE name = 'half'").fetchone()[0] == 0
    assert conn.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID
    conn.close()
    with Store.open(db_path) as store:  # the real migrations still apply afterwards
        assert store.status("1") == "approved"


def test_a_new_database_appears_whole(tmp_path: Path) -> None:
    path = tmp_path / "deep" / "folder" / "reviews.sqlite3"
    Store.open(path).close()
    assert sorted(p.name for p in path.parent.iterdir()) == ["reviews.sqlite3"]
    header = path.read_bytes()[:100]
    assert int.from_bytes(header[68:72], "big") == APPLICATION_ID
    assert int.from_bytes(header[60:64], "big") == LATEST_VERSION
    with pytest.raises(StoreError, match="no review database"):
        Store.open(tmp_path / "absent.sqlite3", readonly=True)
    assert not (tmp_path / "absent.sqlite3").exists()
