"""Shared test set-up: Qt offscreen unless a test starts its own display, and fresh data."""

import os

import pytest

from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")


@pytest.fixture(scope="session")
def lexicon():
    """The packaged lexicon, read once (it is immutable)."""
    return load_lexicon()


@pytest.fixture(scope="session")
def library():
    """The packaged archetype library, read once (it is immutable)."""
    return load_library()
