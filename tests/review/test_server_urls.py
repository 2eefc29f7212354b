"""Naming a server: a bad URL, an unreachable server, a wrong database or role give one clear line;
a password is never taken from a URL, and never shown by any message, exception or ``repr``; it
comes from libpq's own places instead ($PGPASSWORD, ~/.pgpass)."""

from __future__ import annotations

import os
import traceback
from pathlib import Path

import pytest

from pg_server import PASSWORD_ROLE, Panel
from fapreview.cli.main import main
from fapreview.review.engine.location import is_url, mask, parse
from fapreview.review.errors import StoreError, StoreRightsError, StoreUnavailableError
from fapreview.review.rights import grant
from fapreview.review.store import Store

SECRET = "S3cret-pw"


def _everything_said(err: BaseException) -> str:
    """The message, the repr and the whole traceback with what it chains to."""
    return str(err) + repr(err) + "".join(traceback.format_exception(err))


def _one_line(err: BaseException) -> str:
    text = str(err)
    assert "\n" not in text and SECRET not in _everything_said(err)
    return text


@pytest.mark.parametrize("url", [
    f"postgresql://anna:{SECRET}@db.lab.example:5432/panel",
    f"postgres://anna:{SECRET}@/panel?host=/tmp",
    f"postgresql://anna@db.lab.example/panel?sslmode=require&password={SECRET}",
    f"postgresql://anna:{SECRET}@a@b/panel",  # an unencoded @ in the password
    f"POSTGRESQL://anna:{SECRET}@host/panel",
])
def test_a_password_in_the_url_is_refused_and_never_shown(url: str, tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str],
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    assert SECRET not in mask(url)
    for attempt in (lambda: Store.open(url), lambda: parse(url), lambda: grant(url, "bob")):
        with pytest.raises(StoreError, match="holds a password") as caught:
            attempt()
        assert "~/.pgpass" in _one_line(caught.value)
    for argv in (["review", "list", "--db", url], ["db", "init-server", url],
                 ["db", "grant", "bob", "--db", url], ["db", "copy", url, str(tmp_path / "c.sqlite3")],
                 ["db", "copy", str(tmp_path / "none.sqlite3"), url], ["db", "check"]):
        monkeypatch.setenv("FAPREVIEW_DB", url)
        code = main(argv)
        out, err = capsys.readouterr()
        assert code == 2 and SECRET not in out + err and err.count("\n") == 1, (argv, err)
        assert "password" in err or "no review database" in err


def test_urls_and_paths_are_told_apart() -> None:
    assert is_url("postgresql://anna@host/panel") and is_url("postgres:///panel")
    assert not is_url("reviews.sqlite3") and not is_url(Path("postgresql:/x"))
    assert parse("db/r.sqlite3") == Path("db/r.sqlite3")
    assert str(parse("postgresql://anna@host/panel")) == "postgresql://anna@host/panel"


@pytest.mark.parametrize(("url", "error", "words"), [
    ("postgresql://anna@host:notaport/panel", StoreError, "not a valid PostgreSQL URL .its port"),
    ("postgresql://anna@host/panel?nonsense=1", StoreError, "not a valid PostgreSQL URL"),
    ("postgresql://anna@/panel?host=/nonexistent/folder", StoreUnavailableError,
     "cannot reach the review server .* check that it is running"),
    ("postgresql://anna@127.0.0.1:1/panel", StoreUnavailableError, "Connection refused"),
])
def test_bad_urls_and_unreachable_servers_give_one_line(url: str, error: type[Exception], words: str) -> None:
    with pytest.raises(error, match=words) as caught:
        Store.open(url)
    assert url.split("?")[0] in _one_line(caught.value) or "not a valid" in str(caught.value)


def test_a_wrong_database_role_or_password_is_named(pg: Panel, monkeypatch: pytest.MonkeyPatch,
                                                    tmp_path: Path) -> None:
    name = pg.new_database()
    with pytest.raises(StoreError, match="there is no database nowhere on the review server") as caught:
        Store.open(pg.url("nowhere"))
    _one_line(caught.value)
    with pytest.raises(StoreRightsError, match="has no role ghost; .*fapreview db grant ghost") as caught:
        Store.open(pg.url(name, "ghost"))
    _one_line(caught.value)
    with pytest.raises(StoreError, match="holds no review yet: its owner runs `fapreview db init-server"):
        Store.open(pg.url(pg.new_database(template=None)))
    with pg.server.admin(name) as conn:
        conn.execute(f"DROP ROLE IF EXISTS {PASSWORD_ROLE}")
        conn.execute(f"CREATE ROLE {PASSWORD_ROLE} LOGIN PASSWORD '{SECRET}'")
    grant(pg.url(name), PASSWORD_ROLE)
    url = pg.url(name, PASSWORD_ROLE)
    monkeypatch.delenv("PGPASSWORD", raising=False)
    monkeypatch.setenv("PGPASSFILE", str(tmp_path / "absent"))
    with pytest.raises(StoreRightsError, match="wants a password .* ~/.pgpass") as caught:
        Store.open(url)
    _one_line(caught.value)
    monkeypatch.setenv("PGPASSWORD", "not-it")
    with pytest.raises(StoreRightsError, match="refused the password given") as caught:
        Store.open(url)
    _one_line(caught.value)
    monkeypatch.setenv("PGPASSWORD", SECRET)  # libpq's usual places: the environment...
    with Store.open(url) as store:
        assert store.role == PASSWORD_ROLE and SECRET not in repr(store) + repr(store.db) + store.location
    monkeypatch.delenv("PGPASSWORD")
    pgpass = tmp_path / "pgpass"  # ... and ~/.pgpass
    pgpass.write_text(f"*:*:*:{PASSWORD_ROLE}:{SECRET}\n")
    os.chmod(pgpass, 0o600)
    monkeypatch.setenv("PGPASSFILE", str(pgpass))
    with Store.open(url) as store:
        assert store.role == PASSWORD_ROLE and store.ensure_reviewer(PASSWORD_ROLE) == PASSWORD_ROLE


def test_fapreview_db_selects_a_server(pg: Panel, monkeypatch: pytest.MonkeyPatch,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    url = pg.url(pg.new_database())
    monkeypatch.setenv("FAPREVIEW_DB", url)
    with Store.open() as store:
        assert (store.engine, store.location, store.path) == ("postgresql", url, None)
        assert repr(store) == f"<fapreview Store postgresql {url}>"
    assert main(["db", "path"]) == 0 and capsys.readouterr().out == url + "\n"
    assert main(["review", "list"]) == 0 and capsys.readouterr().out == "no candidates\n"
