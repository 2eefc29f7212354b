"""Shared test set-up: Qt offscreen unless a test starts its own display, and fresh data."""

import os
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

# Properties are checked, never timed: Hypothesis' 200 ms deadline fails on a loaded machine (CI
# shares two cores). Speed is the benchmarks' business (tools/bench*.py).
settings.register_profile("fapreview", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "fapreview"))


@pytest.fixture(scope="session")
def lexicon():
    """The packaged lexicon, read once (it is immutable)."""
    return load_lexicon()


@pytest.fixture(scope="session")
def library():
    """The packaged archetype library, read once (it is immutable)."""
    return load_library()


@pytest.fixture(scope="session")
def service():
    """The face's render service for the session (one GL context; the head's scene made once),
    shared by the face's tests and the engines' (their renders are compared with fapreview's)."""
    from fapreview.face.render import RenderService

    svc = RenderService()
    yield svc
    svc.close()


# pg_server lives beside the store's tests; the app's tests start windows on the same server.
sys.path.insert(0, str(Path(__file__).resolve().parent / "review"))


@pytest.fixture(scope="session")
def pg():
    """A real PostgreSQL server for the session, shared by the store's and the app's tests
    (never skipped: a missing server is an error)."""
    from pg_server import PASSWORD_ROLE, TEMPLATE, Panel, Server

    from fapreview.review.rights import init_server
    server = Server(password_roles=(PASSWORD_ROLE,))
    try:
        server.start()
        init_server(server.create_database(TEMPLATE))
        yield Panel(server)
    finally:
        server.remove()
