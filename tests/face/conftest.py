"""One head and one rig for the whole face test session; the render service (one GL context and
the head's scene, made once) is the session's, in ``tests/conftest.py``."""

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
