"""A database written before the store took typed objects still reads the same: ``data/schema3``
holds an SQL dump of a schema-3 file that the earlier code wrote from real core results (through
the store's API, as ``review add`` and the app do) and what list, show, history, the results and
the exports gave for it then (``make_fixture.py`` made both, with that code). Every test runs on
the file itself and on a copy of it on a PostgreSQL server (``fapreview db copy``): both engines
give the same text and the same bytes."""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import sqlite3
from pathlib import Path

import pytest

from fapreview.cli.main import main
from fapreview.core.datafile import dumps
from fapreview.core.jsonio import result_to_dict
from fapreview.review.copy import copy_review
from fapreview.review.schema import LATEST_VERSION
from fapreview.review.store import Store

DATA = Path(__file__).resolve().parent / "data" / "schema3"
EXPECTED = json.loads((DATA / "expected.json").read_text("utf-8"))
APPLICATION_ID = 0x46415052


@pytest.fixture(scope="module", params=["sqlite", "postgresql"])
def old_db(tmp_path_factory: pytest.TempPathFactory, request: pytest.FixtureRequest) -> Path | str:
    path = tmp_path_factory.mktemp("schema3") / "old.sqlite3"
    conn = sqlite3.connect(path)
    conn.execute(f"PRAGMA application_id = {APPLICATION_ID}")
    conn.executescript((DATA / "dump.sql").read_text("utf-8"))
    conn.execute("PRAGMA user_version = 3")
    conn.close()
    if request.param == "sqlite":
        return path
    pg = request.getfixturevalue("pg")
    url = pg.url(pg.new_database())
    with Store.open(path, readonly=True) as source:  # migrates the file to the latest schema
        copy_review(source, url)
    return url


def _run(db: Path | str, *argv: str) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main([*argv, "--db", str(db)])
    return f"exit {code}\n" + out.getvalue()


def _sha(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


# --all: the lead's view, which the recorded listings are (a named reviewer sees no status of
# what they have not judged: test_blind_review.py)
@pytest.mark.parametrize(("name", "argv"), [
    ("list", ("review", "list", "--all")),
    ("list unanimous", ("review", "list", "--policy", "unanimous", "--all")),
    ("list todo anna", ("review", "list", "--todo", "--reviewer", "anna", "--all")),
    ("list approved", ("review", "list", "--status", "approved", "--all")),
    ("history", ("review", "history", "--all")),
    ("show policy", ("review", "show", "1", "--policy", "at-least-2", "--all")),
])
def test_listings_read_the_same(old_db: Path | str, name: str, argv: tuple[str, ...]) -> None:
    assert _run(old_db, *argv) == EXPECTED[name]


def test_every_candidate_shows_the_same(old_db: Path | str) -> None:
    for cid, text in EXPECTED["show"].items():
        assert _run(old_db, "review", "show", cid, "--all") == text, f"review show {cid}"


def test_results_read_back_the_same(old_db: Path | str) -> None:
    with Store.open(old_db, readonly=True) as store:
        got = {rid: _sha(dumps(result_to_dict(store.result(int(rid)))))
               for rid in EXPECTED["result sha256"]}
    assert got == EXPECTED["result sha256"]


#: The schema the export's hashes were recorded at: its number is the one line of ``profiles.json``
#: a later schema changes (``make_fixture.py``).
RECORDED_SCHEMA = 6


def _recorded(path: Path) -> str:
    """A file of the export as it read when its hash was recorded."""
    text = path.read_text()
    if path.name != "profiles.json":
        return text
    line = f'"schema": {LATEST_VERSION},'
    assert text.count(line) == 1, "profiles.json names the schema once"
    return text.replace(line, f'"schema": {RECORDED_SCHEMA},')


@pytest.mark.parametrize("kind", ["static", "animated"])
def test_exports_are_the_same_bytes(old_db: Path | str, tmp_path: Path, kind: str) -> None:
    out = tmp_path / "out"
    # --all: the lead's export (a reviewer's holds only what they may see: test_panel_cli.py)
    line = _run(old_db, "export", "-o", str(out), "--all",
                *(["--animated"] if kind == "animated" else []))
    assert line.replace(str(out), "OUT") == EXPECTED["export"][kind]["stdout"]
    files = {p.name: _sha(_recorded(p)) for p in sorted(out.iterdir())}
    assert files == EXPECTED["export"][kind]["files sha256"]


def test_old_verdicts_stay_on_the_same_samples(old_db: Path | str) -> None:
    """The earlier code recorded its sample verdicts as "1/1", "2/0", ... (indexes: the acts of
    ``make_fixture.py``); read today they judge the same samples, which the command line now
    names 1/2, 2/1, ...: the seeds are those the recorded listing showed with each verdict."""
    with Store.open(old_db, readonly=True) as store:
        judged = {(v.reviewer, v.target.key, v.verdict): store.candidate(v.target.candidate_id)
                  .samples[v.target.sample_index].sample.seed
                  for v in store.history() if v.target.sample_index is not None}
    assert judged == {("anna", "1/1", "reject"): 3578933982, ("anna", "2/0", "approve"): 457190280,
                      ("bob", "2/1", "reject"): 3420841517, ("bob", "7/0", "approve"): 3141116543,
                      ("anna", "8/0", "approve"): 2613022947, ("anna", "10/0", "reject"): 3964924996}
    said = _run(old_db, "review", "history", "2/1", "--all")  # people's 2/1: the first sample
    assert said.splitlines()[1:] == [line for line in EXPECTED["history"].splitlines()
                                     if " 2/1 " in line] and " anna " in said and "approve" in said
