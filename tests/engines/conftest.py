"""The engines' tests share one approved store (a real SQLite file), its export through the real
command line with every engine format, one three.js viewer (headless Chromium) and the session's
render service (``tests/conftest.py``)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest

from engine_helpers import EXPORT_ARGS, Glb, fill, three_viewer
from fapreview.cli.main import main
from fapreview.face.mesh import load_head
from fapreview.face.rig import build_rig
from fapreview.face.scene import AMBIENT, BACKGROUND, LIGHTS
from fapreview.review.store import Store


@pytest.fixture(scope="session")
def rig():
    return build_rig(load_head())


@pytest.fixture(scope="session")
def approved_db(tmp_path_factory, lexicon, library) -> Path:
    path = tmp_path_factory.mktemp("engines") / "review.sqlite3"
    with Store.open(path) as store:
        fill(store, lexicon, library)
    return path


@pytest.fixture(scope="session")
def exported(approved_db: Path, tmp_path_factory) -> Path:
    """``fapreview export`` of the approved store with glTF, ARKit and FACS, animated, with each
    approved sample: the folder."""
    out = tmp_path_factory.mktemp("export") / "approved"
    status = main(["export", "--db", str(approved_db), "--reviewer", "lena", "-o", str(out), *EXPORT_ARGS])
    assert status == 0
    return out


@pytest.fixture(scope="session")
def profiles(exported: Path) -> dict:
    return json.loads((exported / "profiles.json").read_text())


@pytest.fixture(scope="session")
def glb(exported: Path) -> Glb:
    return Glb.read(exported / "approved.glb")


@pytest.fixture(scope="session")
def three() -> Iterator:
    """three.js in headless Chromium with fapreview's lights and background."""
    with three_viewer({"background": BACKGROUND, "ambient": AMBIENT, "directional": LIGHTS}) as viewer:
        yield viewer
