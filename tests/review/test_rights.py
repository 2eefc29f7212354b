"""Rights on a server, enforced by the server: each reviewer connects as their own role and the
tests connect as that role directly (psycopg, bypassing the store) to try what it must not do. And
``db init-server`` / ``db grant`` from the command line, idempotent, refusing an SQLite path."""

from __future__ import annotations

from pathlib import Path

import psycopg
import pytest

from pg_server import Panel
from review_helpers import make_result
from fapreview.cli.main import main
from fapreview.review.engine.location import ServerUrl, parse
from fapreview.review.engine.postgresql import Database
from fapreview.review.errors import NotAStoreError, StoreError, StoreRightsError
from fapreview.review.rights import _ensure_roles, grant, init_server
from fapreview.review.schema import LATEST_VERSION, MIGRATIONS
from fapreview.review.store import Store

INJECTIONS = ("Robert'); DROP TABLE verdicts;--", 'eve"; DROP ROLE fapadmin; --', "x' OR '1'='1",
              "$$; SELECT 1; $$", "100% ?", "名前 ü")


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _ids(conn: psycopg.Connection) -> dict[str, int]:
    return dict(conn.execute("SELECT name, id FROM reviewers").fetchall())


def _refused(conn: psycopg.Connection, sql: str, args: tuple = (), match: str | None = None) -> str:
    with pytest.raises(psycopg.errors.InsufficientPrivilege, match=match) as caught:
        conn.execute(sql, args)
    return str(caught.value)


def test_a_reviewer_role_is_held_to_its_own_verdicts(panel: dict[str, str]) -> None:
    insert = ("INSERT INTO verdicts (reviewer_id, candidate_id, action, verdict, created, uuid)"
              " VALUES (%s, 1, 'verdict', 'approve', '2026-01-01T00:00:00.000Z', gen_random_uuid()::text)")
    with psycopg.connect(panel["anna"], autocommit=True) as anna:
        ids = _ids(anna)
        _refused(anna, insert, (ids["bob"],), "row-level security")  # under another's name
        anna.execute(insert, (ids["anna"],))  # under their own: allowed
        for sql in ("UPDATE verdicts SET verdict = 'reject'", "DELETE FROM verdicts",
                    "TRUNCATE verdicts", "UPDATE tallies SET approvals = 9",
                    "DELETE FROM current_verdicts", "DELETE FROM reviewers",
                    "UPDATE reviewers SET name = 'bob' WHERE name = 'anna'",
                    "ALTER TABLE verdicts DISABLE TRIGGER verdicts_no_update"):
            assert _refused(anna, sql)  # permission denied, or must be owner
        _refused(anna, "INSERT INTO reviewers (name, created) VALUES ('mallory', 'now')",
                 match="row-level security")
        _refused(anna, "INSERT INTO requests (created, created_by, options, request)"
                       " VALUES ('now', %s, '{}', '{}')", (ids["anna"],), "permission denied")
        _refused(anna, "INSERT INTO candidates (request_id, key, pair_a1, k, faps, trace)"
                       " VALUES (1, 'x', 'fear', 0, '{}', '{}')", match="permission denied")
        _refused(anna, "CREATE TABLE verdicts2 (id int)")
        assert anna.execute("SELECT count(*) FROM verdicts").fetchone() == (1,)
    with psycopg.connect(panel["lena"], autocommit=True) as lena:  # the lead: no edits either
        for sql in ("UPDATE verdicts SET verdict = 'reject'", "DELETE FROM verdicts"):
            _refused(lena, sql)
    with psycopg.connect(panel["admin"], autocommit=True) as owner:  # the owner: the triggers
        with pytest.raises(psycopg.errors.RaiseException, match="append-only"):
            owner.execute("TRUNCATE verdicts")
        assert owner.execute("SELECT count(*) FROM verdicts").fetchone() == (1,)


def test_through_the_store_the_refusals_are_one_clear_line(panel: dict[str, str]) -> None:
    with Store.open(panel["anna"]) as anna:
        assert anna.role == "anna" and len(anna.candidates()) == 3  # reviewers read everything
        anna.record_verdict("anna", "1", "approve")
        with pytest.raises(StoreRightsError, match="may record verdicts only under their own name .anna."):
            anna.record_verdict("bob", "1", "reject")
        with pytest.raises(StoreRightsError, match="may register only under their own name"):
            anna.record_verdict("mallory", "1", "reject")
        with pytest.raises(StoreRightsError, match="only the panel's lead adds requests"):
            anna.add_result(make_result(), "anna")
        anna.undo("anna")
        anna.cache_render("1/1", "front", (8, 8), "head", b"\x89PNG\r\n\x1a\n")  # the shared cache
    with Store.open(panel["lena"]) as lena:
        request = lena.add_result(make_result("suspicious", pair=("anger", "disgust")), "lena")
        lena.record_verdict("lena", "4", "approve")  # a lead judges too
        assert lena.candidate(4).request.id == request
    with Store.open(panel["admin"]) as admin:
        assert [(v.reviewer, v.action) for v in admin.history()] == [
            ("anna", "verdict"), ("anna", "undo"), ("lena", "verdict")]
        assert admin.check().ok


def test_names_and_comments_shaped_like_sql_are_stored_verbatim(pg: Panel) -> None:
    url = pg.url(pg.new_database())
    with Store.open(url) as admin:
        admin.add_result(make_result(candidates=1, samples=1), "lena")
    for name in INJECTIONS:
        assert grant(url, name).name == name
    database = url.split("/")[3].split("?")[0]
    for i, name in enumerate(INJECTIONS):
        with Store.open(pg.url(database, name)) as mine:
            assert mine.role == name
            mine.record_verdict(name, "1/1" if i % 2 else "1", "approve",
                                comment=f"'); DELETE FROM verdicts; -- %s %(x)s ? $1 {name}")
    with Store.open(url) as admin:
        history = admin.history()
        assert [v.reviewer for v in history] == list(INJECTIONS)
        assert [v.comment for v in history] == [
            f"'); DELETE FROM verdicts; -- %s %(x)s ? $1 {n}" for n in INJECTIONS]
        assert set(INJECTIONS) <= set(admin.reviewers()) and admin.check().ok
    with pg.server.admin() as conn:
        roles = {r for (r,) in conn.execute("SELECT rolname FROM pg_roles")}
    assert set(INJECTIONS) <= roles and "fapadmin" in roles


def test_init_server_and_grant_from_the_command_line(pg: Panel, capsys: pytest.CaptureFixture[str],
                                                     tmp_path: Path) -> None:
    url = pg.url(pg.new_database(template=None))
    code, out, _ = run(capsys, "db", "init-server", url)
    assert code == 0 and f"review store created at schema {LATEST_VERSION}" in out
    assert "closed to PUBLIC" in out and "fapreview db grant NAME" in out
    code, out, _ = run(capsys, "db", "init-server", url)  # idempotent
    assert code == 0 and "nothing to do" in out
    code, out, _ = run(capsys, "db", "grant", "carla", "--lead", "--db", url)
    assert code == 0 and "carla is a lead and reviewer" in out and "new role" in out and "\\password" in out
    code, out, _ = run(capsys, "db", "grant", "carla", "--db", url)
    assert code == 0 and "existing role" in out
    code, out, _ = run(capsys, "db", "check", "--db", url)
    assert code == 0 and "integrity: ok" in out and "1 reviewers" in out
    for argv in (["db", "grant", "fapadmin", "--db", url], ["db", "grant", "x" * 64, "--db", url]):
        code, _, err = run(capsys, *argv)
        assert code == 2 and err.count("\n") == 1 and ("superuser" in err or "63" in err)
    sqlite = str(tmp_path / "r.sqlite3")
    for argv in (["db", "init-server", sqlite], ["db", "grant", "anna", "--db", sqlite]):
        code, _, err = run(capsys, *argv)
        assert code == 2 and err.count("\n") == 1 and "rights are not a thing" in err
        assert "postgresql:// URL" in err


def test_another_panels_reviewer_cannot_connect(pg: Panel) -> None:
    first, second = pg.new_database(template=None), pg.new_database(template=None)
    for name in (first, second):
        init_server(pg.url(name))
    grant(pg.url(first), "tess")
    Store.open(pg.url(first, "tess")).close()
    with pytest.raises(StoreRightsError, match="may not connect"):
        Store.open(pg.url(second, "tess"))


def test_init_server_refuses_another_programs_database_and_migrates_an_old_one(pg: Panel) -> None:
    foreign = pg.new_database(template=None)
    with pg.server.admin(foreign) as conn:
        conn.execute("CREATE TABLE contacts (name text)")
    with pytest.raises(NotAStoreError, match="database of another program"):
        init_server(pg.url(foreign))
    with pytest.raises(NotAStoreError, match="database of another program"):
        Store.open(pg.url(foreign))
    old = pg.url(pg.new_database(template=None))
    url = parse(old)
    assert isinstance(url, ServerUrl)
    db = Database(url)  # what an older fapreview's init-server left: schema 3
    db.write(_ensure_roles)
    assert db.migrate(MIGRATIONS[:3]) == 3
    db.close()
    with pytest.raises(StoreError, match="schema version 3 and this fapreview needs .*init-server"):
        Store.open(old)
    report = init_server(old)
    assert (report.version_before, report.version) == (3, LATEST_VERSION)
    with Store.open(old) as store:
        assert store.db.schema_version == LATEST_VERSION and store.check().ok


def test_sql_shaped_input_is_verbatim_on_either_engine(store: Store) -> None:
    store.add_result(make_result(candidates=1, samples=1), INJECTIONS[0])
    for name in INJECTIONS:
        store.record_verdict(name, "1", "reject", comment=f"{name} -- '; DROP TABLE tallies; %s ?")
    assert [(v.reviewer, v.comment) for v in store.history()] == [
        (n, f"{n} -- '; DROP TABLE tallies; %s ?") for n in INJECTIONS]
    assert store.candidate(1).request.created_by == INJECTIONS[0]
    assert store.candidates()[0].tally.rejections == len(INJECTIONS) and store.check().ok
