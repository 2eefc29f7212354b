"""End to end with the real store and the real renderer: the editor on a sample, a range changed,
the difference heat map of generated vs corrected, saved as a revision; the new candidate is
selected with its lineage line, its samples and its FAP table; the compare grid's difference map
of a sample vs its range centres; approved, it is exported with its chain. And a library profile
corrected in the editor joins the request form's pairs."""

from __future__ import annotations

import json

import numpy as np
from PySide6.QtCore import Qt
from test_player import pixels
from test_editor import type_in
from test_review_flow import generate_word, key, wait_render
from fapreview.core.review_terms import Target


def image_of(window, face) -> np.ndarray:
    return pixels(window.queue.cached(face.wanted).image).astype(int)


def warm(img: np.ndarray) -> np.ndarray:
    """Pixels of a heat map's red and yellow (moved), not its grey-blue (did not move)."""
    return img[:, :, 0] > img[:, :, 2] + 40


def test_correct_a_sample_see_the_revision_and_export_its_chain(qtbot, make_window, store, render,
                                                                tmp_path):
    window = make_window(store, render, reviewer="ann")
    c = window.controller
    generate_word(qtbot, window, "depressed", samples=2)
    wait_render(qtbot, window)
    parent, on_screen = c.current_candidate, c.current_target
    key(qtbot, window, Qt.Key.Key_E)
    panel = window.editor
    panel.side.setChecked(True)
    panel.difference.setChecked(True)  # generated | corrected as a map of the difference
    qtbot.waitUntil(lambda: panel.corrected.showing_wanted, timeout=20000)
    assert panel.corrected.wanted.mode == "difference"
    agree = image_of(window, panel.corrected)  # nothing changed yet: no colour
    panel.rows[19].slider.setValue((0, 100))  # the upper lid closes instead of opening
    type_in(qtbot, panel.rows[19].value, 60)
    qtbot.waitUntil(lambda: panel.corrected.showing_wanted, timeout=20000)
    edited = image_of(window, panel.corrected)
    h = edited.shape[0]
    eyes, chin = slice(int(0.25 * h), int(0.45 * h)), slice(int(0.72 * h), int(0.85 * h))
    assert warm(edited[eyes]).sum() > warm(agree[eyes]).sum() + 100  # the lid moved
    assert np.abs(edited[chin] - agree[chin]).max() <= 2  # the chin did not
    assert panel.face_caption.text() == "generated | difference"

    qtbot.keyClicks(panel.reason, "eyes should close")
    qtbot.mouseClick(panel.save_button, Qt.MouseButton.LeftButton)
    new = c.current_candidate
    assert (new.id, c.current_target) == (len(c.items), (len(c.items), 0))  # the revision, selected
    assert new.key == f"{parent.key}.r1" and new.faps[19] == (0, 100)
    assert len(new.samples) == 1 + len(parent.samples)
    assert dict(new.samples[0].values) == {**dict(c.plan.sample_values(on_screen)), 19: 60}
    assert window.lineage.text() == f"revision 1 of {parent.key}: by ann, 'eyes should close'"
    assert "FAP 19 (close_t_l_eyelid)" in window.lineage.toolTip()
    row19 = next(r for r in c.fap_rows() if r.fap == 19)
    assert (row19.rule, row19.lo, row19.hi, row19.value) == ("correction", 0, 100, 60)
    assert window.list.tree.findItems(new.label, Qt.MatchFlag.MatchExactly)  # listed

    key(qtbot, window, Qt.Key.Key_G)  # the compare grid: a sample against its range centres
    grid = window.grid
    cell = grid.cells[1]
    qtbot.waitUntil(lambda: cell.face.showing_wanted, timeout=20000)
    plain = pixels(window.queue.cached(cell.face.wanted).image).astype(int)
    qtbot.mouseClick(cell.diff, Qt.MouseButton.LeftButton)
    assert cell.diff.isChecked() and cell.face.wanted.mode == "difference"
    qtbot.waitUntil(lambda: cell.face.showing_wanted, timeout=20000)
    heat = pixels(window.queue.cached(cell.face.wanted).image).astype(int)
    assert (np.abs(heat - plain).max(axis=2) > 30).sum() > 500  # skin recoloured as a heat map
    qtbot.mouseClick(cell.diff, Qt.MouseButton.LeftButton)
    assert cell.face.wanted.mode == "plain"

    key(qtbot, window, Qt.Key.Key_G)
    c.go_to(Target(new.id, 0))
    key(qtbot, window, Qt.Key.Key_A)  # an approved sample approves its revision
    c.store.export(tmp_path / "out", "majority", False)
    data = json.loads((tmp_path / "out" / "profiles.json").read_text())
    (entry,) = [p for p in data["profiles"] if p["provenance"]["candidate"]["store_id"] == new.id]
    chain = entry["provenance"]["lineage"]
    assert [(s["candidate"], s.get("reviewer"), s.get("reason")) for s in chain] == [
        (parent.id, None, None), (new.id, "ann", "eyes should close")]
    assert chain[1]["on_sample"] == f"{on_screen[0]}/{on_screen[1]}"
    assert window.errors.messages == []


def test_a_corrected_library_profile_joins_the_form(qtbot, make_window, store, render, library):
    from fapreview.app.model.library_source import LibrarySource

    window = make_window(store, render, reviewer="bo")
    c = window.controller
    c.load_library = LibrarySource(library, lambda: c.store)  # as fapreview.app.main gives it
    key(qtbot, window, Qt.Key.Key_E)
    panel = window.editor
    panel.profiles.setCurrentText("sadness-0")
    qtbot.mouseClick(panel.findChild(type(panel.save_button), "openProfile"), Qt.MouseButton.LeftButton)
    panel.rows[19].slider.setValue((20, 120))
    qtbot.keyClicks(panel.reason, "the lids should droop")
    qtbot.mouseClick(panel.save_button, Qt.MouseButton.LeftButton)
    assert panel.message.text() == "stored as library profile sadness-0.r1"
    assert panel.editor.source.profile_name == "sadness-0.r1"  # the editor opens the new one
    pairs = [window.form.pair2.itemText(i) for i in range(window.form.pair2.count())]
    assert "sadness-0.r1" in pairs
    window.form.pair1.setCurrentText("fear")
    window.form.pair2.setCurrentText("sadness-0.r1")
    generate_word(qtbot, window, "depressed", samples=1)
    assert c.current_candidate.key == "fear0+sadness-0.r10"
    assert c.current_candidate.parents == ("fear-0", "sadness-0.r1")
    assert window.errors.messages == []
