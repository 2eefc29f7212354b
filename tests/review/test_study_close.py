"""Closing a study, on both engines: the lead closes it, every answer is then final (the store's
triggers refuse a new one, an informed correction too, whoever writes it and however), and its
report is final and anyone's; before, the report is interim, its lead's only, and says "interim"
on every page and file. On a server, the rights hold it whatever a reviewer's role sends."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Iterator
from pathlib import Path

import psycopg
import pytest

from pg_server import Panel
from review_helpers import raw_connection, raw_errors
from study_helpers import numbers, run_panel, two_words
from fapreview.cli.main import main
from fapreview.review.errors import StoreRightsError
from fapreview.review.rights import grant
from fapreview.review.store import Store
from fapreview.review.study.protocol import StudyError

FILES = ("answers.csv", "items.csv", "reviewers.csv")


@pytest.fixture
def study(store: Store) -> int:
    two_words(store)
    sid = store.studies.create("pilot", "lena", ["1", "2"], seed=4)
    run_panel(lambda n, who, **kw: store.studies.answer(sid, n, who, **kw), numbers(store, sid))
    return sid


def test_closing_makes_every_answer_final(store: Store, study: int) -> None:
    n = numbers(store, study)["1/1"]
    store.studies.answer(study, n, "ada", similarity=3, correct=True)  # open: still correctable
    closed = store.studies.close(study, "lena")
    assert closed.closed is not None and closed.closed.closed_by == "lena"
    before = store.studies.answers(study)[1]
    for call in (lambda: store.studies.answer(study, n, "ada", similarity=4, correct=True),
                 lambda: store.studies.answer(study, n, "zoe", label="depressed", intensity=1,
                                              confidence=1),
                 lambda: store.studies.start(study, "zoe")):
        with pytest.raises(StudyError, match="study 1 is closed \\(on .* by lena\\): its answers are final"):
            call()
    with pytest.raises(StudyError, match="study 1 was closed already, on .* by lena"):
        store.studies.close(study, "lena")
    conn = raw_connection(store)  # behind the store's back: the triggers hold it
    try:
        first = before[0]
        with pytest.raises(raw_errors(), match="the study is closed: its answers are final"):
            conn.execute("INSERT INTO study_answers (study_id, trial_id, reviewer_id, phase,"
                         " similarity, created, supersedes) SELECT study_id, trial_id, reviewer_id,"
                         " 'informed', 1, created, id FROM study_answers WHERE id = "
                         "(SELECT max(id) FROM study_answers WHERE phase = 'informed')")
        for sql in ("DELETE FROM study_closures", "UPDATE study_closures SET closed = 'x'"):
            with pytest.raises(raw_errors(), match="a closed study stays closed"):
                conn.execute(sql)
    finally:
        conn.close()
    assert store.studies.answers(study)[1] == before and first.id == before[0].id
    assert store.check().ok


def test_a_reviewers_view_does_not_close_a_study_the_leads_does(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The lead is the review's lead (a reader without a reviewer's sight: ``--all``, recorded, on
    a file the reviewer who stored the first request), not a second notion of the study's own:
    whoever reads as a reviewer, the study's maker too, acts as one."""
    db = tmp_path / "r.sqlite3"
    with Store.open(db) as store:
        two_words(store)
        sid = store.studies.create("pilot", "lena", ["1"], seed=4)
        for who in ("ada", "lena"):  # even the study's maker, reading as a reviewer
            with pytest.raises(StudyError, match=f"closing study 1 is the lead's, and {who} reads "
                                                 r"the review as a reviewer \(--all: the lead's view"):
                store.as_reviewer(who).studies.close(sid, who)
        assert store.studies.get(sid).closed is None
    assert main(["study", "close", "1", "--db", str(db), "--reviewer", "ada"]) == 2
    assert "closing study 1 is the lead's, and ada reads" in capsys.readouterr().err
    # the lead's view is the review's lead's only: who stored its first request (lena)
    assert main(["study", "close", "1", "--db", str(db), "--all", "--reviewer", "ada"]) == 2
    assert "who stored its first request (lena), and ada is not" in capsys.readouterr().err
    assert main(["study", "close", "1", "--db", str(db), "--all", "--reviewer", "lena"]) == 0
    with Store.open(db, readonly=True) as store:
        closure = store.studies.get(sid).closed
        assert closure is not None and closure.closed_by == "lena"
        assert [(v.reviewer, v.shown) for v in store.lead_views()] == [("lena", True)]  # recorded


def _rows(path: Path) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(path.read_text("utf-8"))))


def test_the_report_is_interim_and_the_leads_until_the_study_is_closed(
        store: Store, study: int, target: str | Path, tmp_path: Path,
        capsys: pytest.CaptureFixture[str]) -> None:
    db = str(target)
    code = main(["study", "report", "1", "-o", str(tmp_path / "ben"), "--db", db, "--reviewer", "ben",
                 "--no-thumbnails"])
    err = capsys.readouterr().err
    assert code == 2 and "study 1 is open: its interim report is the lead's, and ben reads the " \
                         "review as a reviewer" in err and not (tmp_path / "ben").exists()
    for who, out in (("lena", "interim"), ("ben", "final")):
        if out == "final":
            assert main(["study", "close", "1", "--db", db, "--all", "--reviewer", "lena"]) == 0
            assert "closed study 1 'pilot' (40 answers): every answer is final" in capsys.readouterr().out
        rep = tmp_path / out
        lead = ["--all"] if who == "lena" else []  # the lead's view; ben's own after the close
        assert main(["study", "report", "1", "-o", str(rep), "--db", db, "--reviewer", who, *lead,
                     "--no-thumbnails"]) == 0
        assert f"({out} report)" in capsys.readouterr().out
        for name in FILES:
            rows = _rows(rep / name)
            assert rows and {r["report"] for r in rows} == {out}, name
        summary = json.loads((rep / "summary.json").read_text())
        assert summary["report"] == out and (summary["closed"] is None) == (out == "interim")
        html = (rep / "report.html").read_text()
        title = html[html.index("<title>"):html.index("</title>")]
        if out == "interim":
            assert "INTERIM" in title and "(study 1) — INTERIM</h1>" in html
            assert '<p class="interim">INTERIM report: study 1 is open' in html
        else:
            assert "INTERIM" not in html and "Final report: the study was closed on " in html


@pytest.fixture
def panel(pg: Panel) -> Iterator[dict[str, str]]:
    name = pg.new_database()
    url = pg.url(name)
    with Store.open(url) as owner:
        two_words(owner)
    for who, lead in (("anna", False), ("lena", True)):
        grant(url, who, lead=lead)
    yield {"admin": url, **{who: pg.url(name, who) for who in ("anna", "lena")}}
    pg.server.drop_database(name)


def test_on_a_server_only_a_lead_closes_and_reads_the_interim_report(panel: dict[str, str]) -> None:
    with Store.open(panel["lena"]) as lena:
        sid = lena.studies.create("pilot", "lena", ["1"], panel=["anna"], seed=4)
    with Store.open(panel["anna"]) as anna:
        anna.studies.answer(sid, 1, "anna", label="depressed", intensity=2, confidence=2)
        with pytest.raises(StudyError, match="closing study 1 is the lead's, and anna reads the "
                                             "review as a reviewer"):
            anna.studies.close(sid, "anna")
        with pytest.raises(StudyError, match="is open: its interim report is the lead's, and anna"):
            anna.studies.report_data(sid)
    with psycopg.connect(panel["anna"], autocommit=True) as raw:  # and the server's rights hold it
        for sql in ("INSERT INTO study_closures (study_id, closed, closed_by) VALUES (1, 'x', 1)",
                    ("INSERT INTO online_runs (study_id, participant, run, bundle, seed, blind_order,"
                     " informed_order, attention, data_digest, source, imported, imported_by)"
                     " VALUES (1, 'p-000000000000', 'r', 'b', 1, '[]', '[]', 'passed', 'd', 's',"
                     " 'x', 1)")):
            with pytest.raises(psycopg.errors.InsufficientPrivilege):
                raw.execute(sql)
    with Store.open(panel["lena"]) as lena:
        assert lena.studies.report_data(sid).study.closed is None  # the lead's interim
        lena.studies.close(sid, "lena")
    with Store.open(panel["anna"]) as anna:
        assert anna.studies.report_data(sid).study.closed is not None  # final: anyone's
        with pytest.raises((StudyError, StoreRightsError), match="closed"):
            anna.studies.answer(sid, 1, "anna", label="joy", intensity=2, confidence=2, correct=True)
        assert anna.check().ok


def test_on_a_server_the_online_tables_are_the_leads_to_fill_and_read_blind(
        panel: dict[str, str]) -> None:
    """The rights of migrations' online raters' step, sent as raw SQL by each role: only a lead
    inserts runs, answers and closings, under their own name; a reviewer's role reads the online
    runs and answers of a study as it reads the other reviewers' answers (once it has finished
    the study, or the study is closed); nobody changes or deletes them."""
    with Store.open(panel["lena"]) as lena:
        sid = lena.studies.create("pilot", "lena", ["1"], panel=["anna"], seed=4)
        trials = len(lena.studies.get(sid).trials)
    run = ("INSERT INTO online_runs (study_id, participant, run, bundle, seed, blind_order,"
           " informed_order, attention, data_digest, source, imported, imported_by)"
           " VALUES (%s, 'p-000000000001', %s, 'b', 1, '[]', '[]', 'passed', %s, 's', 'x',"
           " (SELECT id FROM reviewers WHERE name = %s)) RETURNING id")
    with psycopg.connect(panel["lena"], autocommit=True) as raw:
        with pytest.raises(psycopg.errors.InsufficientPrivilege, match="row-level security"):
            raw.execute(run, (sid, "r-anna", "d-anna", "anna"))  # not under another's name
        found = raw.execute(run, (sid, "r-lena", "d-lena", "lena")).fetchone()
        assert found is not None
        raw.execute("INSERT INTO online_answers (run_id, trial_id, phase, label, intensity, confidence)"
                    " SELECT %s, id, 'blind', 'depressed', 3, 3 FROM study_trials WHERE study_id = %s"
                    " AND number = 1", (found[0], sid))
        with pytest.raises(psycopg.errors.InsufficientPrivilege):
            raw.execute("UPDATE online_runs SET source = 'y'")  # the lead neither edits a run
    with psycopg.connect(panel["admin"], autocommit=True) as raw:  # nor the owner: the triggers
        for sql, words in (("UPDATE online_runs SET source = 'y'", "import a new run instead"),
                           ("DELETE FROM online_answers", "import a new run instead")):
            with pytest.raises(psycopg.errors.RaiseException, match=words):
                raw.execute(sql)

    def seen(url: str) -> tuple[int, int]:
        with psycopg.connect(url, autocommit=True) as raw:
            runs = raw.execute("SELECT count(*) FROM online_runs").fetchone()
            answers = raw.execute("SELECT count(*) FROM online_answers").fetchone()
            assert runs is not None and answers is not None
            return int(runs[0]), int(answers[0])

    assert seen(panel["lena"]) == (1, 1) and seen(panel["admin"]) == (1, 1)
    with Store.open(panel["anna"]) as anna:  # one blind answer of `trials`: not finished
        anna.studies.answer(sid, 1, "anna", label="depressed", intensity=2, confidence=2)
        assert anna.studies.get(sid).closed is None and trials > 1
    assert seen(panel["anna"]) == (0, 0)
    with psycopg.connect(panel["anna"], autocommit=True) as raw:
        for sql in ("UPDATE online_runs SET source = 'y'", "DELETE FROM online_answers",
                    "DELETE FROM study_closures"):
            with pytest.raises(psycopg.errors.InsufficientPrivilege):
                raw.execute(sql)
    with Store.open(panel["lena"]) as lena:
        lena.studies.close(sid, "lena")
    assert seen(panel["anna"]) == (1, 1)  # closed: the online answers are everybody's
    with Store.open(panel["anna"]) as anna:
        data = anna.studies.report_data(sid)
        assert [r.run for r in data.runs] == ["r-lena"] and len(data.online) == 1
        assert anna.check().ok
