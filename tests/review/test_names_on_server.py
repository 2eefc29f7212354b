"""Issue #20's name rule and #21 (13, 15, 16, 17, 18) on a real PostgreSQL server: role names
are compared without case and in one Unicode form by ``db grant``; the panel's group roles are no
reviewers; ``init-server`` is the owner's; the command line records as the role it connects as;
two answers sent at once give the loser a sentence, not a raw server error.

Roles belong to the whole server, which the session shares: each test names its own."""

from __future__ import annotations

import os
import threading
import time
import unicodedata

import psycopg
import pytest

from pg_server import Panel
from review_helpers import make_result
from study_helpers import two_words
from fapreview.cli.main import main
from fapreview.review.errors import StoreRightsError
from fapreview.review.rights import grant
from fapreview.review.store import Store
from fapreview.review.study.protocol import StudyError


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _database(url: str) -> str:
    """The database a URL of the session's server names."""
    return url.rsplit("/", 1)[1].split("?")[0]


def _roles(pg: Panel, like: str) -> list[str]:
    with psycopg.connect(pg.url("postgres")) as conn:
        return sorted(r for (r,) in conn.execute(
            "SELECT rolname FROM pg_roles WHERE lower(rolname) LIKE %s", (like,)).fetchall())


@pytest.fixture
def review(pg: Panel) -> str:
    """A new review store on the server, with one request of two candidates; its owner's URL."""
    url = pg.url(pg.new_database())
    with Store.open(url) as admin:
        admin.add_result(make_result(candidates=2, samples=1), "lena")
    return url


# ------------------------------------------------------------------------ #20: names
@pytest.mark.parametrize("spell, lead", [(str.capitalize, False), (str.upper, True)])
def test_a_name_granted_in_another_case_is_refused(pg, review, capsys, spell, lead) -> None:
    name = f"alma{os.getpid() % 1000}{int(lead)}"
    grant(review, name)
    code, _, err = run(capsys, "db", "grant", spell(name), *(["--lead"] if lead else []),
                       "--db", review)  # main: a second role, and a second vote
    assert code == 2 and len(err.splitlines()) == 1
    assert f"has {name!r} already, which is {spell(name)!r} spelled another way" in err
    assert _roles(pg, name) == [name]
    with Store.open(review) as store:
        assert [n for n in store.reviewers() if n.lower() == name] == [name]


def test_a_name_granted_with_spaces_is_the_role_itself(pg, review, capsys) -> None:
    name = f"abel{os.getpid() % 1000}"
    grant(review, name)
    code, out, _ = run(capsys, "db", "grant", f" {name} ", "--lead", "--db", review)
    assert code == 0 and f"{name} is a lead and reviewer" in out and "existing role" in out
    assert _roles(pg, name) == [name]


def test_a_name_typed_decomposed_is_the_role_typed_composed(pg, review, capsys) -> None:
    nfc = unicodedata.normalize("NFC", f"josé{os.getpid() % 1000}")
    nfd = unicodedata.normalize("NFD", nfc)
    assert run(capsys, "db", "grant", nfd, "--db", review)[0] == 0  # stored composed
    code, out, _ = run(capsys, "db", "grant", nfc, "--lead", "--db", review)
    assert code == 0 and "existing role" in out
    with psycopg.connect(pg.url("postgres")) as conn:
        found = [r for (r,) in conn.execute("SELECT rolname FROM pg_roles").fetchall()
                 if unicodedata.normalize("NFC", r) == nfc]
    assert found == [nfc]
    with Store.open(review) as store:
        assert [n for n in store.reviewers() if n.startswith("jos")] == [nfc]
    with Store.open(pg.url(_database(review), nfc)) as own:
        assert own.role == nfc and own.reviewer_name(nfd) == nfc


def test_two_spellings_never_make_two_approvals(pg, review, capsys) -> None:
    name = f"ines{os.getpid() % 1000}"
    grant(review, name)
    assert run(capsys, "db", "grant", name.upper(), "--lead", "--db", review)[0] == 2
    with Store.open(pg.url(_database(review), name)) as own:
        own.record_verdict(name, "1", "approve")
        own.record_verdict(name.capitalize(), "1", "approve")  # the same reviewer: replaces
        assert own.candidate(1).row.tally.approvals == 1


# ------------------------------------------------------------------ 16. the group roles
@pytest.mark.parametrize("group", ["fapreview_reviewer", "fapreview_lead", "FAPREVIEW_Reviewer"])
def test_a_group_role_is_no_reviewer(review, capsys, group) -> None:
    code, _, err = run(capsys, "db", "grant", group, "--lead", "--db", review)
    assert code == 2 and len(err.splitlines()) == 1
    assert "is a group role of the server, not a person" in err and "ERROR" not in err
    assert "grant each reviewer a role of their own" in err
    with Store.open(review) as store:
        assert not [n for n in store.reviewers() if n.lower().startswith("fapreview_")]


# --------------------------------------------------------- 15. db check says what is true
def test_db_check_does_not_claim_an_earlier_fapreview(review, capsys) -> None:
    with psycopg.connect(review, autocommit=True) as conn:  # as SQL from outside would
        conn.execute("INSERT INTO reviewers (name, created) VALUES ('Zed', 'x'), ('ZED', 'x')")
    code, out, _ = run(capsys, "db", "check", "--db", review)
    assert "note: the reviewers ZED and Zed differ only by case or Unicode form (written by an " \
           "earlier fapreview or from outside fapreview" in out
    assert "stored before names were compared" not in out


# ------------------------------------------------------------- 17. init-server by a reviewer
def test_init_server_by_a_reviewer_is_refused_and_says_why(pg, review, capsys) -> None:
    name = f"rhea{os.getpid() % 1000}"
    grant(review, name)
    database = _database(review)
    code, out, err = run(capsys, "db", "init-server", pg.url(database, name))
    assert code == 2 and out == "" and "closed to PUBLIC" not in err
    assert f"the role {name} does not own the database {database}" in err
    with pytest.raises(StoreRightsError):
        from fapreview.review.rights import init_server
        init_server(pg.url(database, name))


# ----------------------------------------------------------- 13. the role, not the login
def test_without_a_reviewer_named_the_cli_records_as_the_role(pg, review, capsys, monkeypatch) -> None:
    monkeypatch.delenv("FAPREVIEW_REVIEWER", raising=False)
    name = f"otto{os.getpid() % 1000}"
    grant(review, name)
    url = pg.url(_database(review), name)
    code, out, err = run(capsys, "review", "approve", "1", "--db", url)
    assert code == 0, err
    assert f"recorded #1: {name} approves 1" in out
    code, out, _ = run(capsys, "review", "list", "--todo", "--db", url)
    assert code == 0 and [line.split()[0] for line in out.splitlines()[1:]] == ["2"]
    code, _, err = run(capsys, "review", "approve", "2", "--reviewer", "root", "--db", url)
    assert code == 2 and len(err.splitlines()) == 1  # the refusal names both: who was asked for
    assert "recording a verdict of 'root'" in err and f"to the role {name}" in err


# ------------------------------------------------------- 18. two answers sent at once
def _waiting_on_a_lock(admin: psycopg.Connection) -> bool:
    row = admin.execute("SELECT count(*) FROM pg_stat_activity WHERE wait_event_type = 'Lock'"
                        " AND datname = current_database()").fetchone()
    return row is not None and bool(row[0])


def test_two_answers_sent_at_once_give_the_loser_a_sentence(pg, review) -> None:
    with Store.open(review) as store:
        two_words(store)
        sid = store.studies.create("race", "lena", ["3/1"], panel=["quinn"], seed=5)
        store.studies.answer(sid, 1, "quinn", label="depressed", intensity=3, confidence=3)
        trial, who = (store.studies.get(sid).trial(1).id,
                      store.db.read(lambda tx: tx.execute(
                          "SELECT id FROM reviewers WHERE name = 'quinn'").fetchone()[0]))
    winner = psycopg.connect(review)  # the other answer, inserted and not yet committed
    winner.execute("INSERT INTO study_answers (study_id, trial_id, reviewer_id, phase, similarity,"
                   " created, uuid) VALUES (%s, %s, %s, 'informed', 4, 'x', gen_random_uuid())",
                   (sid, trial, who))
    caught: list[BaseException] = []

    def loser() -> None:
        with Store.open(review) as other:
            try:
                other.studies.answer(sid, 1, "quinn", similarity=6)
            except BaseException as err:  # the test reads it
                caught.append(err)

    thread = threading.Thread(target=loser)
    thread.start()
    with psycopg.connect(review, autocommit=True) as admin:
        deadline = time.monotonic() + 30
        while not _waiting_on_a_lock(admin):  # the loser's insert waits for the winner's row
            assert time.monotonic() < deadline and thread.is_alive()
            time.sleep(0.02)
    winner.commit()
    winner.close()
    thread.join(30)
    assert len(caught) == 1 and isinstance(caught[0], StudyError), caught
    message = str(caught[0])
    assert "you have answered item 1 of study" in message and "--correct" in message
    assert "duplicate key" not in message
    with Store.open(review) as store:
        assert [a.similarity for a in store.studies.answers(sid)[1] if a.phase == "informed"] == [4]


# ------------------------------------------------------- #20: the server holds the rule
def _register_outside_fapreview(pg: Panel, review: str, role: str) -> psycopg.errors.RaiseException:
    """``role`` made by SQL, without `db grant`, inserting its own reviewers row: what the
    server raises."""
    database = _database(review)
    with psycopg.connect(review, autocommit=True) as admin:
        admin.execute(f'CREATE ROLE "{role}" LOGIN IN ROLE fapreview_reviewer')
        admin.execute(f'GRANT CONNECT ON DATABASE "{database}" TO "{role}"')
    with psycopg.connect(pg.url(database, role), autocommit=True) as own:
        with pytest.raises(psycopg.errors.RaiseException) as info:
            own.execute("INSERT INTO reviewers (name, created) VALUES (%s, 'x')", (role,))
    return info.value


def test_a_role_cannot_register_a_second_spelling_with_sql(pg, review) -> None:
    """"Quill" beside the reviewer "quill": the server refuses it (main: a second reviewer, a
    second vote)."""
    name = f"quill{os.getpid() % 1000}"
    grant(review, name)
    refused = _register_outside_fapreview(pg, review, name.capitalize())
    assert (f"the reviewer name {name.capitalize()} is the stored reviewer {name} spelled "
            "another way") in str(refused)
    with Store.open(review) as store:
        assert [n for n in store.reviewers() if n.lower() == name] == [name]


def test_a_composed_and_a_decomposed_name_meet_on_the_server(pg, review) -> None:
    nfc = unicodedata.normalize("NFC", f"zoé{os.getpid() % 1000}")
    grant(review, nfc)
    refused = _register_outside_fapreview(pg, review, unicodedata.normalize("NFD", nfc))
    assert f"is the stored reviewer {nfc} spelled another way" in str(refused)
