"""The export dialog's engine formats in the real window, on a file and on the tests' PostgreSQL
server: the summary names the glTF, ARKit and FACS files before anything is written, and the
export writes them beside the store's own files (a .glb the Khronos validator accepts)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QLabel

from fapreview.app.adapters.engines import EngineAdapter
from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.model.controller import ReviewController
from fapreview.app.widgets.export_dialog import ExportDialog
from fapreview.app.widgets.window import MainWindow
from fapreview.core.generate import Options, Request, generate
from fapreview.review.store import Store

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(params=["sqlite", "postgresql"])
def approved(request, tmp_path, lexicon, library):
    """A review with joy-0 approved (and its second sample rejected): its target."""
    if request.param == "sqlite":
        target: str = str(tmp_path / "review.sqlite3")
    else:
        pg = request.getfixturevalue("pg")
        name = pg.new_database()
        request.addfinalizer(lambda: pg.server.drop_database(name))
        target = pg.url(name)
    with Store.open(target) as store:
        store.add_result(generate(Request("joy", options=Options(samples=2, seed=3)), lexicon, library), "lena")
        store.record_verdict("lena", "1", "approve")
        store.record_verdict("lena", "1/2", "reject")
    return target


def test_the_dialog_exports_gltf_arkit_and_facs(qtbot, approved, lexicon, library, errors, tmp_path):
    store = StoreAdapter.open(approved)
    controller = ReviewController(lexicon, library, store, "lena")
    window = MainWindow(controller, None, errors, open_store=StoreAdapter.open, is_server=StoreAdapter.is_server,
                        engines=EngineAdapter.over)  # type: ignore[arg-type]
    qtbot.addWidget(window)
    window.show()
    try:
        window.export()
        dialog = window.dialogs["export"]
        assert isinstance(dialog, ExportDialog)
        assert set(dialog.formats) == {"gltf", "arkit", "facs"}
        before = dialog.summary.text()
        assert "approved.glb" not in before
        dialog.formats["gltf"].setChecked(True)
        dialog.formats["arkit"].setChecked(True)
        dialog.each_sample.setChecked(True)
        assert "approved.glb" in dialog.summary.text() and "joy-0_livelink.csv" in dialog.summary.text()
        assert dialog.export_button.isEnabled()
        out = tmp_path / "for-engines"
        dialog.folder.setText(str(out))
        qtbot.mouseClick(dialog.export_button, Qt.MouseButton.LeftButton)
        assert errors.messages == []
        result = dialog.findChild(QLabel, "exportResult")
        assert result is not None and "approved.glb" in result.text()
        names = sorted(p.name for p in out.iterdir())
        assert {"approved.glb", "arkit.json", "joy-0_livelink.csv", "profiles.json", "summary.csv"} <= set(names)
        assert not (out / "facs.json").exists()
        proc = subprocess.run(["node", str(ROOT / "tools" / "npm" / "validate-gltf.mjs"), str(out / "approved.glb")],
                              capture_output=True, text=True, timeout=300)
        report = json.loads(proc.stdout)[0]
        assert proc.returncode == 0 and report["issues"]["numErrors"] == 0 and report["issues"]["numWarnings"] == 0
        import pygltflib

        names = pygltflib.GLTF2().load(str(out / "approved.glb")).meshes[0].extras["targetNames"]
        assert names == ["joy-0", "joy-0/sample1"]  # sample 2 was rejected
    finally:
        window.close()
        controller.close()
