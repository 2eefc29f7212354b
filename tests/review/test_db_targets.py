"""Issue #21 (3, 4, 5, 14, 20): what ``--db`` (or ``$FAPREVIEW_DB``, or the app's Open database)
names before anything opens it. A libpq keyword string is refused without a character of it
repeated; another scheme than postgresql:// is refused with the list of schemes; an empty text
is refused; a named pipe, a device, a folder, a symbolic link loop is named as what it is, at
once (a pipe never blocks); and nothing is created on the way. Files alone: SQLite."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from fapreview.cli.main import main
from fapreview.review.errors import StoreError
from fapreview.review.store import Store

SECRET = "S3cret-pw"
KEYWORDS = f"host=127.0.0.1 port=5499 dbname=panel user=alice password={SECRET}"


def refused(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    """The one line a refused command prints (exit 2, nothing else on stderr or stdout)."""
    assert main(list(argv)) == 2
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("fapreview: error: "), err
    assert captured.out == ""
    return err[0]


def _tree(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty working folder, with no $FAPREVIEW_DB to fall back on."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("FAPREVIEW_DB", raising=False)
    monkeypatch.setenv("FAPREVIEW_REVIEWER", "anna")
    return tmp_path


# ------------------------------------------------------------- 3. a libpq connection string
@pytest.mark.parametrize("argv", [["review", "list"], ["review", "add", "depressed"],
                                  ["review", "approve", "1"], ["db", "check"], ["export", "-o", "o"],
                                  ["db", "path"]])
@pytest.mark.parametrize("db", [KEYWORDS, f"dbname=panel password={SECRET}",
                                f"./reviews-password={SECRET}.sqlite3"])
def test_a_connection_string_is_refused_without_repeating_it(here, capsys, argv, db):
    line = refused(capsys, *argv, "--db", db)
    assert SECRET not in line and "127.0.0.1" not in line and "alice" not in line
    assert "looks like a PostgreSQL connection string" in line and "postgresql://" in line
    assert "~/.pgpass" in line
    assert _tree(here) == []  # no file whose name holds the password


def test_a_connection_string_without_a_password_is_refused_too(here, capsys):
    line = refused(capsys, "review", "add", "depressed", "--db", "host=db.lab dbname=panel")
    assert "connection string (key=value settings)" in line and "db.lab" not in line
    assert _tree(here) == []


def test_a_connection_string_in_the_environment_is_refused(here, capsys, monkeypatch):
    monkeypatch.setenv("FAPREVIEW_DB", KEYWORDS)
    line = refused(capsys, "review", "add", "depressed")
    assert SECRET not in line and "connection string" in line and _tree(here) == []


def test_the_store_refuses_it_for_the_app_as_well(here):
    with pytest.raises(StoreError) as info:
        Store.open(KEYWORDS)
    assert SECRET not in str(info.value) and "connection string" in str(info.value)


def test_a_file_name_with_an_equals_sign_is_still_a_file(here, capsys):
    assert main(["review", "add", "depressed", "--samples", "1", "--db", "run=3.sqlite3"]) == 0
    assert (here / "run=3.sqlite3").is_file()


# ---------------------------------------------------------------------- 4. another scheme
@pytest.mark.parametrize("db, scheme", [("postgresq://lena@127.0.0.1:5499/panel", "postgresq"),
                                        ("sqlite:///reviews.sqlite3", "sqlite"),
                                        ("https://example.org/panel", "https"),
                                        ("PostgreSQ://lena@host/panel", "PostgreSQ")])
def test_an_unknown_scheme_is_refused_with_the_known_ones(here, capsys, db, scheme):
    line = refused(capsys, "review", "add", "depressed", "--db", db)
    assert f"{scheme!r} is not a scheme fapreview knows" in line
    assert "postgresql://, postgres://" in line
    assert _tree(here) == []  # no ./postgresq:/lena@.../panel


def test_a_server_url_missing_a_slash_is_refused(here, capsys):
    line = refused(capsys, "review", "add", "depressed", "--db", "postgresql:/lena@host/panel")
    assert "starts postgresql:// (two slashes)" in line and _tree(here) == []


# ------------------------------------------------------------------------------- 14. empty
@pytest.mark.parametrize("db", ["", "  "])
def test_an_empty_db_is_refused_not_taken_for_the_default(here, capsys, db):
    assert "named by an empty text" in refused(capsys, "review", "list", "--db", db)
    assert "named by an empty text" in refused(capsys, "db", "path", "--db", db)


# ------------------------------------------------------------------ 5. pipes and devices
def _cli(*argv: str, cwd: Path, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    """The command in a process of its own (a hang is a timeout, not a stuck test run)."""
    env = {k: v for k, v in os.environ.items() if k != "FAPREVIEW_DB"}
    return subprocess.run([sys.executable, "-m", "fapreview", *argv], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


@pytest.mark.parametrize("argv", [["review", "list"], ["review", "add", "depressed"],
                                  ["db", "check"]])
def test_a_named_pipe_as_db_is_refused_at_once(here, argv):
    os.mkfifo(here / "pipe")
    done = _cli(*argv, "--db", "pipe", cwd=here)  # main: waited for a writer, for ever
    assert done.returncode == 2
    assert done.stderr.strip() == ("fapreview: error: pipe is a named pipe (FIFO), not a regular "
                                   "file (opening it would wait for another program to write to "
                                   "it); a review database is an SQLite file")


def test_a_device_as_db_is_named_a_device(here, capsys):
    line = refused(capsys, "review", "list", "--db", "/dev/zero")
    assert "/dev/zero is a device, not a regular file" in line and "empty file" not in line


def test_a_folder_as_db_is_named_a_folder(here, capsys):
    assert "is a folder, not a file" in refused(capsys, "review", "list", "--db", str(here))


# -------------------------------------------------------------------- 20. symbolic links
@pytest.fixture
def loop(here: Path) -> Path:
    (here / "a").symlink_to("b")
    (here / "b").symlink_to("a")
    return here / "a"


@pytest.mark.parametrize("argv", [["review", "list"], ["review", "add", "depressed"]])
def test_a_symlink_loop_as_db_is_named_a_loop(loop, capsys, argv):
    line = refused(capsys, *argv, "--db", str(loop))
    assert "is a symbolic link loop" in line and "creates one" not in line


def test_a_dangling_link_as_db_is_named(here, capsys):
    (here / "gone").symlink_to("nowhere.sqlite3")
    line = refused(capsys, "review", "add", "depressed", "--db", "gone")
    assert "gone is a symbolic link to nowhere.sqlite3, which does not exist" in line
    assert not (here / "nowhere.sqlite3").exists()


@pytest.mark.parametrize("argv", [["export", "-o", "{loop}"], ["export", "-o", "{loop}/new"],
                                  ["db", "backup", "{loop}"], ["db", "backup", "{loop}/x.sqlite3"],
                                  ["study", "report", "1", "-o", "{loop}"],
                                  ["archetypes", "export", "-o", "{loop}"],
                                  ["rules", "fit", "-o", "{loop}/set.json"]])
def test_an_output_into_a_symlink_loop_says_so(loop, capsys, argv):
    db = loop.parent / "r.sqlite3"
    assert main(["review", "add", "depressed", "--samples", "1", "--db", str(db)]) == 0
    assert main(["review", "approve", "1", "--db", str(db)]) == 0
    capsys.readouterr()
    line = refused(capsys, *[a.format(loop=loop) for a in argv], "--db", str(db))
    assert "is a symbolic link loop" in line and "Not a directory" not in line


@pytest.mark.parametrize("argv", [["export", "-o", "pipe"], ["db", "backup", "pipe"],
                                  ["archetypes", "export", "-o", "pipe"]])
def test_an_output_onto_a_named_pipe_is_refused_at_once(here, capsys, argv):
    os.mkfifo(here / "pipe")
    for setup in (["review", "add", "depressed", "--samples", "1"], ["review", "approve", "1"],
                  ["archetypes", "correct", "fear-0", "--set", "3=100:200", "-m", "wider"]):
        assert main([*setup, "--db", "r.sqlite3"]) == 0
    capsys.readouterr()
    done = _cli(*argv, "--db", "r.sqlite3", cwd=here)  # its own process: main blocked
    assert done.returncode == 2 and "pipe" in done.stderr and len(done.stderr.splitlines()) == 1
    assert any(said in done.stderr for said in ("named pipe", "is not a folder", "already exists"))


def test_salvage_refuses_a_pipe(here):
    os.mkfifo(here / "pipe")
    done = _cli("db", "copy", "--salvage", "pipe", "new.sqlite3", cwd=here)
    assert done.returncode == 2 and "pipe is a named pipe" in done.stderr
    assert not (here / "new.sqlite3").exists()
