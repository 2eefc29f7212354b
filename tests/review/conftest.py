"""Fixtures of the store tests: a fresh database file per test."""

from __future__ import annotations

from pathlib import Path

import pytest

from fapreview.review.store import Store


@pytest.fixture
def db_path(tmp_path: Path) -> Path:
    return tmp_path / "reviews.sqlite3"


@pytest.fixture
def store(db_path: Path):
    with Store.open(db_path) as s:
        yield s
