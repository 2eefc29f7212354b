"""The app's tests run the real parts: a real SQLite file in a temporary folder (never ``db/``), the
real render service (one GL context for the session), real Qt widgets (offscreen)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from fapreview.app.controller import ReviewController
from fapreview.app.errors import ErrorChannel
from fapreview.app.services import RenderAdapter, StoreAdapter
from fapreview.app.window import MainWindow


@pytest.fixture(scope="session")
def render() -> Iterator[RenderAdapter]:
    """One render service for the session (an EGL context per test would be slow, and deleting
    one tears down the display others use)."""
    adapter = RenderAdapter()
    adapter.service_ready.result(timeout=60)
    yield adapter
    adapter.close()


@pytest.fixture
def db_path(tmp_path: Path) -> Path:
    return tmp_path / "review.sqlite3"


@pytest.fixture
def store(db_path: Path) -> Iterator[StoreAdapter]:
    s = StoreAdapter.open(db_path)
    yield s
    s.close()


@pytest.fixture
def errors(qapp) -> ErrorChannel:
    return ErrorChannel()


@pytest.fixture
def make_window(qtbot, lexicon, library, errors):
    """A real window over a store and a renderer (or none); closed after the test."""
    made: list[MainWindow] = []

    def make(store, render, reviewer: str | None = None, library_=None) -> MainWindow:
        controller = ReviewController(lexicon, library_ or library, store, reviewer)
        window = MainWindow(controller, render, errors, open_store=StoreAdapter.open)
        qtbot.addWidget(window)
        with qtbot.waitActive(window):  # window shortcuts need the active window, offscreen too
            window.show()
            window.activateWindow()
        made.append(window)
        return window

    yield make
    for w in made:
        w.close()
