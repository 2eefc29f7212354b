"""The panel's rules held by the server, tried as an attacker would: raw SQL through psycopg,
connected as a reviewer's role, as a lead's and as the owner's (the review is owned by an
ordinary role, ``owned_panel.py``). Each attack fails, and the whole review reads the same after
it as before (every table, as the superuser sees it)."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import psycopg
import pytest

from owned_panel import Urls
from review_helpers import make_result
from fapreview.review.copy import copy_review
from fapreview.review.errors import StoreError, StoreRightsError
from fapreview.review.rights import grant, init_server
from fapreview.review.store import TABLES, Store

NOW = "2026-01-01T00:00:00.000Z"
#: The revision of the issue: FAP 3 past its bound, FAP 999 and a key that is no FAP.
BAD_FAPS = '{"3": [0, 99999999], "999": [1, 2], "x": "y"}'
PNG = b"\x89PNG\r\n\x1a\n" + b"alice's face"


def everything(url: str) -> dict[str, list[tuple[Any, ...]]]:
    """Every row of every table, the derived ones and the roles' memberships included."""
    with psycopg.connect(url, autocommit=True) as conn:
        out = {t: sorted(conn.execute(f"SELECT * FROM {t}").fetchall(), key=repr)
               for t in (*TABLES, "current_verdicts", "tallies")}
        out["roles"] = sorted(conn.execute(
            "SELECT r.rolname, r.rolcanlogin, g.rolname FROM pg_roles r LEFT JOIN pg_auth_members m"
            " ON m.member = r.oid LEFT JOIN pg_roles g ON g.oid = m.roleid"
            " WHERE r.rolname NOT LIKE 'pg\\_%'").fetchall(), key=repr)
    return out


@contextmanager
def unchanged(urls: Urls) -> Iterator[None]:
    before = everything(urls.admin)
    yield
    assert everything(urls.admin) == before


def refused(conn: psycopg.Connection, sql: str, args: tuple[Any, ...] = (),
            match: str | None = None) -> None:
    with pytest.raises(psycopg.Error, match=match):
        conn.execute(sql, args)


def ids(conn: psycopg.Connection) -> dict[str, int]:
    return dict(conn.execute("SELECT name, id FROM reviewers").fetchall())


@pytest.fixture
def judged(owned: Urls) -> Urls:
    """bob approves candidate 1 and answers study 1's first trial blind; alice approves 2."""
    with Store.open(owned.bob) as bob:
        bob.record_verdict("bob", "1", "approve", "bob's own words")
        bob.studies.answer(1, 1, "bob", label="depressed", intensity=3, confidence=3)
    with Store.open(owned.alice) as alice:
        alice.record_verdict("alice", "2", "approve")
    return owned


def one(conn: psycopg.Connection, sql: str, args: tuple[Any, ...] = ()) -> Any:
    """The single value ``sql`` gives."""
    row = conn.execute(sql, args).fetchone()
    assert row is not None, sql
    return row[0]


def _verdict(conn: psycopg.Connection, who: str, candidate: int) -> int:
    return int(one(conn, "SELECT v.id FROM verdicts v JOIN reviewers p ON p.id = v.reviewer_id"
                         " WHERE p.name = %s AND v.candidate_id = %s", (who, candidate)))


# --------------------------------------------------------------------------- a reviewer's role


def test_a_reviewer_undoes_and_supersedes_only_their_own_verdicts(judged: Urls) -> None:
    with psycopg.connect(judged.admin) as admin:
        bobs, alices = _verdict(admin, "bob", 1), _verdict(admin, "alice", 2)
    insert = ("INSERT INTO verdicts (reviewer_id, candidate_id, action, verdict, created, supersedes,"
              " undoes, uuid) VALUES (%s, %s, %s, %s, %s, %s, %s, gen_random_uuid()::text)")
    with unchanged(judged), psycopg.connect(judged.alice, autocommit=True) as alice:
        me = ids(alice)["alice"]
        # the forged undo: under alice's own id, undoing bob's verdict
        refused(alice, insert, (me, 1, "undo", None, NOW, None, bobs), "its own reviewer")
        refused(alice, insert, (me, 1, "undo", None, NOW, alices, alices), "its own reviewer")  # not on 1
        refused(alice, insert, (me, 1, "verdict", "reject", NOW, bobs, None), "supersedes only")
        refused(alice, insert, (ids(alice)["bob"], 1, "verdict", "reject", NOW, None, None),
                "row-level security")
    with Store.open(judged.bob) as bob:  # and bob's own undo still undoes bob's verdict
        undone = bob.undo("bob")
        assert undone is not None and undone.undoes == bobs


def test_a_reviewer_answers_and_corrects_only_as_the_protocol_allows(judged: Urls) -> None:
    with psycopg.connect(judged.admin) as admin:
        bobs = one(admin, "SELECT id FROM study_answers")
        trial = {n: t for n, t in admin.execute("SELECT number, id FROM study_trials"
                                                " WHERE study_id = 1")}
    insert = ("INSERT INTO study_answers (study_id, trial_id, reviewer_id, phase, label, intensity,"
              " confidence, similarity, created, supersedes, uuid)"
              " VALUES (%s, %s, %s, %s, %s, %s, %s, %s, %s, %s, gen_random_uuid()::text)")
    with Store.open(judged.lena) as lena:
        assert lena.studies.create("second", "lena", ["2/2"], seed=1) == 2  # open to everybody
    with unchanged(judged), psycopg.connect(judged.alice, autocommit=True) as alice:
        me = ids(alice)["alice"]
        # the forged answer: alice's, superseding bob's blind answer
        refused(alice, insert, (1, trial[1], me, "blind", "suspicious", 1, 1, None, NOW, bobs),
                "its own reviewer")
        refused(alice, insert, (1, trial[1], me, "blind", "joy", 1, 1, None, NOW, None),
                "one of the study's choices")
        refused(alice, insert, (2, trial[1], me, "blind", "depressed", 1, 1, None, NOW, None),
                "a trial of its own study")
    with unchanged(judged), psycopg.connect(judged.carol, autocommit=True) as carol:
        refused(carol, insert, (1, trial[2], ids(carol)["carol"], "blind", "depressed", 1, 1, None,
                                NOW, None), "panel")  # carol is not on the panel
    with Store.open(judged.bob) as bob:  # bob answers the other two: his blind phase is over
        for number in (2, 3):
            bob.studies.answer(1, number, "bob", label="suspicious", intensity=2, confidence=2)
    with unchanged(judged), psycopg.connect(judged.bob, autocommit=True) as bob:
        refused(bob, insert, (1, trial[1], ids(bob)["bob"], "blind", "suspicious", 1, 1, None, NOW,
                              bobs), "final once they are all in")


def test_a_reviewer_writes_no_render_anybody_else_reads(judged: Urls) -> None:
    with Store.open(judged.lena) as lena:  # the lead's render: shared
        lena.cache_render("1/1", "front", (8, 8), "head", PNG.replace(b"alice", b"lena"))
    with unchanged(judged), psycopg.connect(judged.alice, autocommit=True) as alice:
        assert alice.execute("UPDATE renders SET png = %s", (PNG,)).rowcount == 0
        assert alice.execute("DELETE FROM renders").rowcount == 0
        refused(alice, "INSERT INTO renders (sample_id, digest, owner, view, width, height, head,"
                       " png, created) VALUES (1, repeat('0', 64), '', 'front', 8, 8, 'head', %s, %s)",
                (PNG, NOW), "row-level security")
        refused(alice, "INSERT INTO renders (sample_id, digest, owner, view, width, height, head,"
                       " png, created) VALUES (1, repeat('0', 64), 'bob', 'front', 8, 8, 'head', %s, %s)",
                (PNG, NOW), "row-level security")
    with Store.open(judged.alice) as alice:  # her own render is hers alone
        alice.cache_render("1/1", "front", (8, 8), "head", PNG)
        assert alice.cached_render("1/1", "front", (8, 8), "head") == PNG
    with Store.open(judged.bob) as bob:
        assert bob.cached_render("1/1", "front", (8, 8), "head") == PNG.replace(b"alice", b"lena")


def test_rows_fapreview_cannot_read_are_refused_at_insert(judged: Urls) -> None:
    revision = ("INSERT INTO revisions (reviewer_id, parent_id, root_id, created, reason, correction,"
                " changes, faps, trace, provenance, seed, sigma_divisor, samples, uuid) VALUES"
                " (%s, 1, 1, %s, 'r', '{}', '[]', %s, '{}', %s, 1, 3, %s, gen_random_uuid()::text)")
    good_samples = '[{"seed": 1, "values": {"3": 200}}]'
    with unchanged(judged), psycopg.connect(judged.alice, autocommit=True) as alice:
        me = ids(alice)["alice"]
        refused(alice, revision, (me, NOW, BAD_FAPS, "not json", good_samples), "revisions.faps")
        refused(alice, revision, (me, NOW, '{"3": [160, 230]}', "not json", good_samples),
                "revisions.provenance")
        refused(alice, revision, (me, NOW, '{"3": [160, 230]}', "{}", '[{"seed": 1, "values": {"3": 9999999}}]'),
                "revisions.samples")
        refused(alice, revision, (me, NOW, '{"3": [-5, 230]}', "{}", good_samples),  # unidirectional
                "revisions.faps")
        refused(alice, "INSERT INTO profile_revisions (reviewer_id, created, parent_name, parent,"
                       " faps, reason, correction, changes, uuid) VALUES (%s, %s, 'sadness-0', '{}',"
                       " '{\"999\": [1, 2]}', 'r', '{}', '[]', gen_random_uuid()::text)", (me, NOW),
                "profile_revisions.faps")
    with unchanged(judged), psycopg.connect(judged.lena, autocommit=True) as lena:
        refused(lena, "INSERT INTO studies (name, created, created_by, seed, settings)"
                      " VALUES ('s', %s, %s, 1, '{\"mode\": \"film\", \"choices\": []}')",
                (NOW, ids(lena)["lena"]), "studies.settings")
        refused(lena, "INSERT INTO study_trials (study_id, number, kind, intended, fap_values, source)"
                      " VALUES (1, 99, 'control', 'joy', '{\"3\": 99999}', '{}')", (),
                "study_trials.fap_values")


def test_a_group_role_gives_no_second_vote(judged: Urls) -> None:
    with unchanged(judged), psycopg.connect(judged.lena, autocommit=True) as lena:
        lena.execute("SET ROLE fapreview_reviewer")
        refused(lena, "INSERT INTO reviewers (name, created) VALUES ('fapreview_reviewer', %s)",
                (NOW,), "row-level security")
        refused(lena, "INSERT INTO verdicts (reviewer_id, candidate_id, action, verdict, created)"
                      " VALUES (%s, 1, 'verdict', 'reject', %s)", (ids(lena)["bob"], NOW),
                "row-level security")
        lena.execute("RESET ROLE")
        lena.execute("SET ROLE fapreview_lead")
        refused(lena, "INSERT INTO verdicts (reviewer_id, candidate_id, action, verdict, created)"
                      " VALUES (%s, 1, 'verdict', 'reject', %s)", (ids(lena)["lena"], NOW),
                "permission denied")
    with unchanged(judged):
        for group in ("fapreview_lead", "fapreview_reviewer", "keeper"):
            with pytest.raises(StoreRightsError, match="group role|owns the review"):
                grant(judged.keeper, group)


# ------------------------------------------------------------------------------ a lead's role


def test_a_lead_adds_requests_and_studies_only_under_their_own_name(judged: Urls) -> None:
    with unchanged(judged), psycopg.connect(judged.lena, autocommit=True) as lena:
        alice = ids(lena)["alice"]
        refused(lena, "INSERT INTO requests (created, created_by, options, request)"
                      " VALUES (%s, %s, '{}', '{}')", (NOW, alice), "under their own name")
        refused(lena, "INSERT INTO studies (name, created, created_by, seed, settings) VALUES"
                      " ('s', %s, %s, 1, '{\"mode\": \"still\", \"choices\": [\"joy\"]}')",
                (NOW, alice), "under their own name")
        refused(lena, "INSERT INTO rule_sets (name, digest, body, created, created_by)"
                      " VALUES ('fitted', repeat('a', 64), '{}', %s, %s)", (NOW, alice),
                "under their own name")
        refused(lena, "INSERT INTO verdicts (reviewer_id, candidate_id, action, verdict, created)"
                      " VALUES (%s, 1, 'verdict', 'reject', %s)", (alice, NOW), "row-level security")
        refused(lena, "UPDATE verdicts SET verdict = 'reject'", (), "permission denied")


# ---------------------------------------------------------------------------- the owner's role


def test_the_owner_records_under_no_name(judged: Urls) -> None:
    verdict = ("INSERT INTO verdicts (reviewer_id, candidate_id, action, verdict, created, uuid)"
               " VALUES (%s, 2, 'verdict', 'reject', %s, gen_random_uuid()::text)")
    with unchanged(judged), psycopg.connect(judged.keeper, autocommit=True) as keeper:
        refused(keeper, verdict, (ids(keeper)["bob"], NOW), "row-level security")
        refused(keeper, "INSERT INTO study_answers (study_id, trial_id, reviewer_id, phase, label,"
                        " intensity, confidence, created) SELECT 1, id, %s, 'blind', 'depressed', 1,"
                        " 1, %s FROM study_trials WHERE number = 2", (ids(keeper)["alice"], NOW),
                "row-level security")
    with unchanged(judged), Store.open(judged.keeper) as keeper:  # the issue's `--reviewer bob`
        for name in ("bob", "ghost"):
            with pytest.raises(StoreError, match="refused"):
                keeper.record_verdict(name, "2", "reject")


def test_db_check_on_the_server_sees_a_rule_lifted(judged: Urls) -> None:
    with Store.open(judged.keeper) as keeper:
        assert keeper.check().ok
    with psycopg.connect(judged.keeper, autocommit=True) as keeper:
        keeper.execute("ALTER TABLE verdicts NO FORCE ROW LEVEL SECURITY")
    with psycopg.connect(judged.admin, autocommit=True) as admin:
        admin.execute("GRANT SELECT ON study_trials TO fapreview_reviewer")
    with Store.open(judged.keeper) as keeper:
        problems = keeper.check().problems
    assert any("row-level security on verdicts is not forced" in p for p in problems)
    assert any("may read study_trials" in p for p in problems)


def test_the_owner_copies_a_whole_review_in_and_the_rules_stay(owned_template: Any,
                                                               tmp_path: Any) -> None:
    """`db copy` into an empty review is the owner's one way to write others' rows: it lifts the
    forced row-level security for its own transaction only."""
    source = tmp_path / "lab.sqlite3"
    with Store.open(source) as lab:
        lab.add_result(make_result(candidates=2, samples=1), "lena")
        lab.record_verdict("bob", "1", "approve")
        lab.record_verdict("alice", "2", "reject")
    pg = owned_template  # the session's server, where the role keeper exists
    name = pg.new_database(template=None)
    try:
        with pg.server.admin() as conn:
            conn.execute(f'ALTER DATABASE "{name}" OWNER TO keeper')
        target = pg.url(name, "keeper")
        init_server(target)
        with Store.open(source, readonly=True) as lab:
            copy_review(lab, target)
        with Store.open(target) as keeper:
            assert [(v.reviewer, str(v.target)) for v in keeper.history()] == [("bob", "1"),
                                                                              ("alice", "2")]
            assert keeper.check().ok  # forced again
            with pytest.raises(StoreError, match="refused"):
                keeper.record_verdict("bob", "2", "reject")
    finally:
        pg.server.drop_database(name)
