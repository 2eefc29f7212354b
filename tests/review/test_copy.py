"""``fapreview db copy SRC DST``: a whole review from a file to a server and back, verified, giving
byte-identical exports from either engine; a target that holds anything is refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pg_server import Panel
from review_helpers import make_result, snapshot
from fapreview.cli.main import main
from fapreview.cli.correction_words import parse_correction
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
from fapreview.core.ruleset import Params, RuleSet
from fapreview.review.copy import copy_review, review_digest
from fapreview.review.errors import StoreError
from fapreview.review.profile_revisions import library_text
from fapreview.review.export import export
from fapreview.review.rights import grant
from fapreview.review.store import Store

PNG = b"\x89PNG\r\n\x1a\n" + bytes(range(256))


def _judged(path: Path) -> Path:
    """A file with real results (one made with a rule set, which the review keeps), verdicts with
    floats and comments of every kind, undos, renders."""
    with Store.open(path) as store:
        lexicon, library = load_lexicon(), load_library()
        store.add_result(generate(Request("depressed", options=Options(samples=2, seed=3)), lexicon, library), "anna")
        fitted = RuleSet("panel", Params(rule4_factor=0.4), provenance={"source": "a test"})
        store.add_result(generate(Request(None, 0.4, -2.1, options=Options(samples=1, rules=fitted)),
                                  lexicon, library), "bob")  # keeps the set too
        for i, (who, target, verdict) in enumerate([
                ("anna", "1", "approve"), ("bob", "1", "approve"), ("carl", "1", "reject"),
                ("anna", "2/2", "approve"), ("bob", "3", "reject"), ("anna", "5", "approve"),
                ("zoë", "6/1", "approve"), ("anna", "1/2", "reject")]):
            store.record_verdict(who, target, verdict, comment=f"«{who}» 'n°{i}'\n%s ?",  # type: ignore[arg-type]
                                 seconds=[None, 0.1, 1e-7, 12.5, 3.0][i % 5])
        store.undo("carl")
        store.undo("anna")
        store.cache_render("1/1", "front", (64, 64), "head:1", PNG)
    return path


def test_a_file_to_a_server_and_back_reads_and_exports_the_same(pg: Panel, tmp_path: Path) -> None:
    source = _judged(tmp_path / "lab.sqlite3")
    url = pg.url(pg.new_database())
    back = tmp_path / "back.sqlite3"
    with Store.open(source, readonly=True) as s:
        there = copy_review(s, url)
        assert there.counts == {"reviewers": 4, "requests": 2, "candidates": 8, "samples": 12,
                                "verdicts": 10, "renders": 1, "revisions": 0,
                                "profile_revisions": 0, "lead_views": 0, "studies": 0, "study_trials": 0,
                                "study_panel": 0, "study_sessions": 0, "study_answers": 0,
                                "online_runs": 0, "online_answers": 0, "study_closures": 0,
                                "rule_sets": 1}
        digest, history = review_digest(s), s.history()
        export(s, tmp_path / "from_file")
    with Store.open(url) as server:
        assert there.digest == digest == review_digest(server) and server.history() == history
        assert server.cached_render("1/1", "front", (64, 64), "head:1") == PNG
        export(server, tmp_path / "from_server")
        assert copy_review(server, back).digest == digest
        server.record_verdict("dora", "8", "approve")  # ids go on after the copied ones
        assert server.history()[-1].id == history[-1].id + 1
    with Store.open(back, readonly=True) as returned:
        export(returned, tmp_path / "back_again")
        assert returned.history() == history and returned.check().ok
    assert snapshot(tmp_path / "from_file") == snapshot(tmp_path / "from_server") == snapshot(
        tmp_path / "back_again")


def test_a_target_that_holds_anything_is_refused(pg: Panel, tmp_path: Path) -> None:
    source = tmp_path / "lab.sqlite3"
    with Store.open(source) as s:
        s.add_result(make_result(), "anna")
    name = pg.new_database()
    grant(pg.url(name), "anna")  # a reviewer registered already
    with Store.open(source, readonly=True) as s:
        with pytest.raises(StoreError, match=r"is not empty \(1 reviewers\).*init-server.*copy.*grant"):
            copy_review(s, pg.url(name))
        with pytest.raises(StoreError, match="already exists"):
            copy_review(s, source)
        with Store.open(pg.url(name)) as server:
            assert server.check().counts["requests"] == 0  # nothing was written
    left = sorted(p.name for p in tmp_path.iterdir() if not p.name.endswith(("-wal", "-shm")))
    assert left == ["lab.sqlite3"]  # no half-made copy


def test_db_copy_and_backup_from_the_command_line(pg: Panel, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    source = _judged(tmp_path / "lab.sqlite3")
    url = pg.url(pg.new_database())
    assert main(["db", "copy", str(source), url]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"copied {source} to {url}: 4 reviewers, 2 requests, 8 candidates") and "digest" in out
    assert main(["db", "copy", str(source), url]) == 2
    assert "is not empty" in capsys.readouterr().err
    assert main(["db", "backup", str(tmp_path / "b.sqlite3"), "--db", url]) == 0
    assert capsys.readouterr().out == f"backed up {url} to {tmp_path / 'b.sqlite3'}\n"
    with Store.open(tmp_path / "b.sqlite3", readonly=True) as copy, Store.open(source, readonly=True) as s:
        assert review_digest(copy) == review_digest(s)
    assert sorted(p.name for p in tmp_path.iterdir() if not p.name.endswith(("-wal", "-shm"))) == [
        "b.sqlite3", "lab.sqlite3"]


def _revised(path: Path) -> Path:
    """A file with revisions (one of a revision, approved; one rejected) and corrected library
    profiles, beside the judged results."""
    _judged(path)
    with Store.open(path) as store:
        first = store.add_revision("anna", "1/2", parse_correction("«lids» close", ["19=-200:-50"],
                                                                   ["19=-100"]), samples=2, seed=8)
        second = store.add_revision("bob", first.id, parse_correction("jaw 'n°2'", ["3=100:200"]),
                                    samples=1, seed=9)
        store.add_revision("carl", "2", parse_correction("no jaw", drops=["3"]), samples=1, seed=10)
        store.record_verdict("anna", second.id, "approve")
        store.record_verdict("bob", f"{first.id}/1", "approve")
        parent = load_library().profiles_of("sadness")[0]
        made = store.correct_archetype("zoë", parent, parse_correction("droop", ["19=20:120"]))
        store.correct_archetype("anna", made.profile, parse_correction("again", ["20=0:50"]))
    return path


def test_revisions_copy_to_a_server_and_back_and_export_the_same_bytes(pg: Panel,
                                                                       tmp_path: Path) -> None:
    source = _revised(tmp_path / "lab.sqlite3")
    url = pg.url(pg.new_database())
    with Store.open(source, readonly=True) as s:
        there = copy_review(s, url)
        assert (there.counts["revisions"], there.counts["profile_revisions"]) == (3, 2)
        chains, corrected = s.lineages(r.id for r in s.candidates()), s.corrected_profiles()
        export(s, tmp_path / "from_file")
    with Store.open(url) as server:
        assert there.digest == review_digest(server) and server.check().ok
        assert server.lineages(r.id for r in server.candidates()) == chains
        assert server.corrected_profiles() == corrected
        assert library_text(corrected, 5) == library_text(server.corrected_profiles(), 5)
        export(server, tmp_path / "from_server")
        copy_review(server, tmp_path / "back.sqlite3")
        later = server.add_revision("dora", "1", parse_correction("later", ["3=1:2"]))
        assert later.key == "fear0+sadness0.r4"  # ids go on after the copied ones
    with Store.open(tmp_path / "back.sqlite3", readonly=True) as back:
        export(back, tmp_path / "back_again")
        assert back.lineages(r.id for r in back.candidates()) == chains and back.check().ok
    exported = json.loads((tmp_path / "from_file" / "profiles.json").read_text())
    assert any("lineage" in p["provenance"] for p in exported["profiles"])
    assert snapshot(tmp_path / "from_file") == snapshot(tmp_path / "from_server") == snapshot(
        tmp_path / "back_again")
