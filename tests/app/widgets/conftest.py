"""The Qt side of the app's tests: one real render service for the session, an error channel,
real windows over a store (offscreen), closed after each test, and a review on the tests' real
PostgreSQL server with its reviewers' roles."""

from __future__ import annotations

import threading
from collections.abc import Iterator

import pytest

from review_helpers import make_result
from fapreview.app.adapters.render import RenderAdapter
from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.model.controller import ReviewController
from fapreview.app.widgets.errors import ErrorChannel
from fapreview.app.widgets.window import MainWindow
from fapreview.review.rights import grant
from fapreview.review.store import Store


def wait_started(port: RenderAdapter, timeout: float = 60) -> None:
    """Block until the render service is up; raise what kept it from starting."""
    done = threading.Event()
    outcome: list[BaseException | None] = []

    def started(error: BaseException | None) -> None:
        outcome.append(error)
        done.set()

    port.when_started(started)
    assert done.wait(timeout), "the render service did not start in time"
    if outcome[0] is not None:
        raise outcome[0]


@pytest.fixture(scope="session")
def render() -> Iterator[RenderAdapter]:
    """One render service for the session (an EGL context per test would be slow, and deleting
    one tears down the display others use)."""
    adapter = RenderAdapter()
    wait_started(adapter)
    yield adapter
    adapter.close()


@pytest.fixture
def panel(pg):
    """A server database with 3 candidates x 2 samples (stored by the owner, as "lead"), reviewers
    anna and bob and the lead lena: (admin URL, role -> URL)."""
    name = pg.new_database()
    admin = pg.url(name)
    with Store.open(admin) as store:
        store.add_result(make_result(candidates=3, samples=2), "lead")
    for role in ("anna", "bob"):
        grant(admin, role)
    grant(admin, "lena", lead=True)
    yield admin, {role: pg.url(name, role) for role in ("anna", "bob", "lena")}
    pg.server.drop_database(name)


@pytest.fixture
def errors(qapp) -> ErrorChannel:
    return ErrorChannel()


@pytest.fixture
def make_window(qtbot, lexicon, library, errors):
    """A real window over a store and a renderer (or none); closed after the test."""
    made: list[MainWindow] = []

    def make(store, render, reviewer: str | None = None, library_=None) -> MainWindow:
        controller = ReviewController(lexicon, library_ or library, store, reviewer)
        window = MainWindow(controller, render, errors, open_store=StoreAdapter.open,
                            is_server=StoreAdapter.is_server)
        qtbot.addWidget(window)
        with qtbot.waitActive(window):  # window shortcuts need the active window, offscreen too
            window.show()
            window.activateWindow()
        made.append(window)
        return window

    yield make
    for w in made:
        w.close()
