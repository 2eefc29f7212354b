"""One head, one rig and one render service for the whole face test session (a GL context and
the head's scene are made once; every render test reuses them)."""

from __future__ import annotations

import pytest

from fapreview.face.rig import build_rig
from fapreview.face.mesh import load_head


@pytest.fixture(scope="session")
def head():
    return load_head()


@pytest.fixture(scope="session")
def rig(head):
    return build_rig(head)


@pytest.fixture(scope="session")
def service():
    from fapreview.face.render import RenderService

    svc = RenderService()
    yield svc
    svc.close()
