"""Fixtures of the store tests: a fresh database per test, on each engine.

``store`` (and ``target``, ``new_target``) run every test that takes them twice: on a new SQLite
file and on a new database of a real PostgreSQL server. The server is a throwaway cluster started
once per session (``pg_server.py``, the ``pg`` fixture of ``tests/conftest.py``, which the app's
tests share); each test's database is a copy of a template that
``fapreview db init-server`` prepared, dropped when the test ends. A test about files alone pins
the engine: ``@pytest.mark.parametrize("engine", ["sqlite"], indirect=True)``.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from pg_server import Panel
import owned_panel
from review_helpers import make_result
from fapreview.review.rights import grant
from fapreview.review.store import Store

ENGINES = ("sqlite", "postgresql")


@pytest.fixture(params=ENGINES)
def engine(request: pytest.FixtureRequest) -> str:
    return request.param


@pytest.fixture
def new_target(engine: str, tmp_path: Path, request: pytest.FixtureRequest) -> Iterator[Callable[[], str | Path]]:
    """Makes fresh, empty review stores of this test's engine: a path or a server URL."""
    made: list[str] = []
    count = itertools.count()

    def make() -> str | Path:
        if engine == "sqlite":
            return tmp_path / f"reviews{next(count) or ''}.sqlite3"
        panel: Panel = request.getfixturevalue("pg")
        made.append(panel.new_database())
        return panel.url(made[-1])

    yield make
    if made:
        panel = request.getfixturevalue("pg")
        for name in made:
            panel.server.drop_database(name)


@pytest.fixture
def target(new_target: Callable[[], str | Path]) -> str | Path:
    return new_target()


@pytest.fixture
def db_path(tmp_path: Path) -> Path:
    return tmp_path / "reviews.sqlite3"


@pytest.fixture
def store(target: str | Path) -> Iterator[Store]:
    with Store.open(target) as s:
        yield s


@pytest.fixture
def panel(pg: Panel) -> dict[str, str]:
    """A review on the server with one request of 3 candidates: reviewers anna and bob, lead
    lena; their URLs by name, and the owner's as "admin" (the rights tests')."""
    name = pg.new_database()
    url = pg.url(name)
    with Store.open(url) as admin:
        admin.add_result(make_result(candidates=3, samples=2), "lena")
    for who, lead in (("anna", False), ("bob", False), ("lena", True)):
        grant(url, who, lead=lead)
    return {"admin": url, **{who: pg.url(name, who) for who in ("anna", "bob", "lena")}}


@pytest.fixture(scope="session")
def owned_template(pg: Panel) -> Panel:
    """The session's owned panel (``owned_panel.py``), made once."""
    owned_panel.make_template(pg)
    return pg


@pytest.fixture
def owned(owned_template: Panel) -> Iterator[owned_panel.Urls]:
    """A fresh copy of the owned panel: its URLs by role, dropped at the end."""
    urls = owned_panel.copy(owned_template)
    yield urls
    owned_template.server.drop_database(urls.database)
