"""The app's tests run the real parts: a real SQLite file in a temporary folder (never ``db/``), the
real render service (one GL context for the session), real Qt widgets (offscreen).

This file imports no Qt and no part of the app at the top: ``model/`` must import the app's model
itself, with Qt blocked (its conftest), and ``widgets/`` brings the Qt fixtures.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

if TYPE_CHECKING:
    from fapreview.app.adapters.store import StoreAdapter


@pytest.fixture
def db_path(tmp_path: Path) -> Path:
    return tmp_path / "review.sqlite3"


@pytest.fixture
def store(db_path: Path) -> Iterator[StoreAdapter]:
    from fapreview.app.adapters.store import StoreAdapter

    s = StoreAdapter.open(db_path)
    yield s
    s.close()
