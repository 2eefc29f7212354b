"""The correction editor in the window, with the real renderer: E opens it on the sample on screen;
its sliders, fields and buttons reach the model and the model's state reaches them; bad input
gets the core's message in the panel and nothing is stored; the corrected face re-renders while
the slider moves and differs from the generated one where the edited FAP acts and nowhere else."""

from __future__ import annotations

from typing import Any

import numpy as np
from PySide6.QtCore import Qt
from test_player import pixels
from test_review_flow import generate_word, key, wait_render

from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.model.ports import LineageStep
from fapreview.app.widgets.editor_panel import DRAG_SIZE


def type_in(qtbot, box, value) -> None:
    """Type into one of a row's boxes as the expert does: clear it, type, Enter."""
    box.setFocus()
    box.selectAll()
    qtbot.keyClicks(box, str(value))
    qtbot.keyClick(box, Qt.Key.Key_Return)


def open_editor(qtbot, window, word: str = "depressed"):
    generate_word(qtbot, window, word, samples=2)
    wait_render(qtbot, window)
    key(qtbot, window, Qt.Key.Key_E)
    assert window.tabs.currentWidget() is window.editor
    return window.editor, window.editor.editor


def test_widgets_and_model_both_ways_and_bad_input(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="ann")
    panel, editor = open_editor(qtbot, window)
    c = window.controller
    assert editor.source.target == c.current_target
    assert set(panel.rows) == set(c.current_candidate.faps)
    row = panel.rows[3]  # open_jaw
    lo, hi = editor.ranges[3]
    assert row.slider.value() == (lo, hi) and int(row.value.text()) == editor.values[3]
    # widget -> model
    row.slider.setValue((lo, hi + 100))
    assert editor.ranges[3] == (lo, hi + 100)
    assert panel.message.text() == "a correction needs a reason: say why the profile changes"
    qtbot.keyClicks(panel.reason, "wider mouth")
    assert editor.reason == "wider mouth" and panel.message.text() == ""
    assert panel.changes.text() == f"FAP 3 (open_jaw): [{lo}, {hi}] -> [{lo}, {hi + 100}]"
    type_in(qtbot, row.value, hi + 80)
    assert editor.values[3] == hi + 80 and panel.corrected.wanted == editor.corrected_key("front", 512)
    # model -> widget
    qtbot.mouseClick(panel.findChild(type(panel.save_button), "revert"), Qt.MouseButton.LeftButton)
    assert row.slider.value() == (lo, hi) and int(panel.rows[3].value.text()) == editor.values[3]

    # bad input: the core's message where the expert looks, nothing stored
    panel.rows[3].slider.setValue((-20, hi))
    assert "unidirectional and cannot go below 0" in panel.message.text()
    panel.rows[3].slider.setValue((lo, hi))
    for typed, said in (("2", "high level"), ("70", "FAP 70 does not exist")):
        panel.add_box.setEditText(typed)
        qtbot.mouseClick(panel.findChild(type(panel.save_button), "addButton"),
                         Qt.MouseButton.LeftButton)
        assert said in panel.message.text()
    type_in(qtbot, panel.rows[31].value, editor.ranges[31][1] + 5)
    assert "outside the corrected range" in panel.message.text()
    type_in(qtbot, panel.rows[31].value, editor.ranges[31][0])
    panel.reason.clear()
    before = len(c.items)
    qtbot.mouseClick(panel.save_button, Qt.MouseButton.LeftButton)
    assert "needs a reason" in panel.message.text()
    qtbot.keyClicks(panel.reason, "lower brow")
    qtbot.mouseClick(panel.save_button, Qt.MouseButton.LeftButton)  # the real store: a revision
    assert panel.message.text().startswith(f"stored as candidate {before + 1} (a revision")
    c.reload()
    assert len(c.items) == before + 1 and c.current_candidate.id == before + 1

    # add and drop FAPs; one the head cannot show is marked
    qtbot.waitUntil(lambda: bool(c.display.cannot_show), timeout=20000)
    panel.open_current()
    panel.add_box.setEditText("65 raise_l_ear")
    qtbot.keyClick(panel.add_box.lineEdit(), Qt.Key.Key_Return)
    assert 65 in panel.editor.ranges and "not shown by this head" in panel.rows[65].label.text()
    qtbot.mouseClick(panel.rows[5].drop, Qt.MouseButton.LeftButton)
    assert 5 not in panel.rows and panel.editor.dropped() == [5]
    assert window.errors.messages == []


def test_flicker_and_side_by_side(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="bea")
    panel, editor = open_editor(qtbot, window, "sad")
    assert panel.corrected.isVisible() and not panel.generated.isVisible()
    key(qtbot, window, Qt.Key.Key_T)
    assert editor.showing == "generated" and panel.generated.isVisible()
    assert not panel.corrected.isVisible()
    panel.side.setChecked(True)
    assert panel.generated.isVisible() and panel.corrected.isVisible()


def test_corrected_face_differs_only_where_the_fap_acts(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="cal")
    panel, editor = open_editor(qtbot, window)
    lo, hi = editor.ranges[3]
    panel.rows[3].dragging.emit(True)  # a handle is held: a quick small render
    panel.rows[3].slider.setValue((lo, hi + 300))
    type_in(qtbot, panel.rows[3].value, hi + 300)
    assert panel.corrected.wanted.size == DRAG_SIZE
    qtbot.waitUntil(lambda: panel.corrected.showing_wanted, timeout=20000)
    panel.rows[3].dragging.emit(False)  # let go: the full size follows
    assert panel.corrected.wanted.size == 512
    panel.side.setChecked(True)
    qtbot.waitUntil(lambda: panel.corrected.showing_wanted and panel.generated.showing_wanted,
                    timeout=20000)
    before = pixels(window.queue.cached(panel.generated.wanted).image).astype(int)
    after = pixels(window.queue.cached(panel.corrected.wanted).image).astype(int)
    changed = np.abs(before - after).max(axis=2) > 8
    h, w = changed.shape
    assert changed[h // 2:, w // 5: 4 * w // 5].sum() > 1000  # the mouth and the jaw moved
    assert changed[: h // 2].sum() == 0  # eyes, brows, forehead: untouched
    assert changed[:, : w // 5].sum() == 0 and changed[:, 4 * w // 5:].sum() == 0


class Revising(StoreAdapter):
    """The real store; a revision "makes" the second candidate, with a lineage."""

    asked: Any = None  # what the last revision or correction was asked with

    def revise(self, reviewer, target, correction, *, samples, seed, sigma_divisor):
        self.asked = (reviewer, target, dict(correction.ranges))
        return self.candidates()[1].id

    def lineage(self, candidate_id):
        root = self.candidates()[0].id
        if candidate_id != self.candidates()[1].id:
            return [LineageStep(candidate_id)]
        return [LineageStep(root), LineageStep(candidate_id, root, "dan", "today", "eyes should close")]

    def correct_archetype(self, reviewer, profile, correction):
        self.asked = (reviewer, profile.name, dict(correction.ranges))
        return profile.name


def test_saving_a_revision_and_an_archetype_through_the_port(qtbot, make_window, db_path, render):
    store = Revising.open(db_path)
    window = make_window(store, render, reviewer="dan")
    panel, editor = open_editor(qtbot, window)
    c = window.controller
    lo, hi = editor.ranges[19]
    panel.rows[19].slider.setValue((lo - 50, hi))
    qtbot.keyClicks(panel.reason, "eyes should close")
    qtbot.mouseClick(panel.save_button, Qt.MouseButton.LeftButton)
    assert store.asked == ("dan", (c.items[0].id, 0), {19: (lo - 50, hi)})
    assert c.current_candidate.id == c.items[1].id
    assert panel.message.text().startswith(f"stored as candidate {c.items[1].id}")
    assert window.lineage.text() == f"revision 1 of {c.items[0].key}: by dan, 'eyes should close'"
    assert "revision 1 by dan at today: eyes should close" in window.lineage.toolTip()

    panel.profiles.setCurrentText("sadness-0")
    qtbot.mouseClick(panel.findChild(type(panel.save_button), "openProfile"),
                     Qt.MouseButton.LeftButton)
    assert panel.editor.source.kind == "archetype" and "library profile sadness-0" in panel.title.text()
    assert not panel.rows[sorted(panel.rows)[0]].value.isEnabled()  # no sample: centres shown
    fap = sorted(panel.editor.ranges)[0]
    a, b = panel.editor.ranges[fap]
    panel.rows[fap].slider.setValue((a, b + 10))
    qtbot.keyClicks(panel.reason, "wider")
    qtbot.mouseClick(panel.save_button, Qt.MouseButton.LeftButton)
    assert store.asked == ("dan", "sadness-0", {fap: (a, b + 10)})
    assert panel.message.text() == "stored as library profile sadness-0"
    store.close()


def test_a_range_handle_moved_redraws_the_sample_at_its_place(qtbot, make_window, store, render):
    """Narrowing a range re-draws the sample inside it at its z-score (new centre + z x new
    sigma, sigma = length / the sampling's divisor), the old face stays on screen, undimmed,
    until the new one is ready, and the new face differs from it."""
    window = make_window(store, render, reviewer="dee")
    panel, editor = open_editor(qtbot, window)
    qtbot.waitUntil(lambda: panel.corrected.showing_wanted, timeout=20000)
    fap = 3
    (lo, hi), value = editor.ranges[fap], editor.values[fap]
    divisor = panel.corrections.sigma_divisor
    z = (value - (lo + hi) / 2) / ((hi - lo) / divisor)
    new_lo, new_hi = lo + (hi - lo) // 2, hi + (hi - lo)  # moved up and made longer
    want = (new_lo + new_hi) / 2 + z * (new_hi - new_lo) / divisor
    before = panel.corrected.grab().toImage()
    old_key = panel.corrected.key
    panel.rows[fap].dragging.emit(True)
    panel.rows[fap].slider.setValue((new_lo, new_hi))
    assert abs(editor.values[fap] - want) <= 0.5 and new_lo <= editor.values[fap] <= new_hi
    assert editor.values[fap] != value and int(panel.rows[fap].value.text()) == editor.values[fap]
    # the render is on its way: the old face is still painted as it was (no veil, no words)
    assert panel.corrected.key == old_key and panel.corrected.grab().toImage() == before
    assert panel.corrected.wanted.size == DRAG_SIZE
    qtbot.waitUntil(lambda: panel.corrected.showing_wanted, timeout=20000)
    panel.rows[fap].dragging.emit(False)
    qtbot.waitUntil(lambda: panel.corrected.showing_wanted, timeout=20000)
    assert panel.corrected.key.size == 512 and dict(panel.corrected.key.values)[fap] == editor.values[fap]
    old = pixels(window.queue.cached(old_key).image).astype(int)
    new = pixels(window.queue.cached(panel.corrected.key).image).astype(int)
    assert (np.abs(old - new).max(axis=2) > 8).sum() > 500  # the jaw moved on screen


def test_typed_numbers_get_the_cores_message_and_store_nothing(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="eve")
    panel, editor = open_editor(qtbot, window)
    c = window.controller
    before = len(c.items)
    qtbot.keyClicks(panel.reason, "a typed value")
    row = panel.rows[31]
    lo, hi = editor.ranges[31]
    assert row.lo_box.isVisible() and row.hi_box.isVisible() and row.value.isVisible()
    type_in(qtbot, row.value, hi + 700)  # far beyond the slider's reach: not clamped
    assert editor.values[31] == hi + 700 and row.value.text() == str(hi + 700)
    said = f"the sample's value {hi + 700} is outside the corrected range [{lo}, {hi}]"
    assert said in panel.message.text()
    qtbot.mouseClick(panel.save_button, Qt.MouseButton.LeftButton)
    assert said in panel.message.text() and len(c.items) == before
    type_in(qtbot, row.value, lo)
    type_in(qtbot, row.lo_box, hi + 5)  # lo above hi: refused in words
    assert editor.ranges[31] == (hi + 5, hi)
    assert f"lower bound {hi + 5} is above upper bound {hi}" in panel.message.text()
    qtbot.mouseClick(panel.save_button, Qt.MouseButton.LeftButton)
    assert len(c.items) == before
    type_in(qtbot, row.hi_box, "ten")
    assert "FAP 31: the upper bound must be a whole number, got 'ten'" == panel.message.text()
    assert len(c.items) == before and window.errors.messages == []
