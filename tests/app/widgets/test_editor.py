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
    assert row.slider.value() == (lo, hi) and row.value.value() == editor.values[3]
    # widget -> model
    row.slider.setValue((lo, hi + 100))
    assert editor.ranges[3] == (lo, hi + 100)
    assert panel.message.text() == "a correction needs a reason: say why the profile changes"
    qtbot.keyClicks(panel.reason, "wider mouth")
    assert editor.reason == "wider mouth" and panel.message.text() == ""
    assert panel.changes.text() == f"FAP 3 (open_jaw): [{lo}, {hi}] -> [{lo}, {hi + 100}]"
    row.value.setValue(hi + 80)
    assert editor.values[3] == hi + 80 and panel.corrected.wanted == editor.corrected_key("front", 512)
    # model -> widget
    qtbot.mouseClick(panel.findChild(type(panel.save_button), "revert"), Qt.MouseButton.LeftButton)
    assert row.slider.value() == (lo, hi) and panel.rows[3].value.value() == editor.values[3]

    # bad input: the core's message where the expert looks, nothing stored
    panel.rows[3].slider.setValue((-20, hi))
    assert "unidirectional and cannot go below 0" in panel.message.text()
    panel.rows[3].slider.setValue((lo, hi))
    for typed, said in (("2", "high level"), ("70", "FAP 70 does not exist")):
        panel.add_box.setEditText(typed)
        qtbot.mouseClick(panel.findChild(type(panel.save_button), "addButton"),
                         Qt.MouseButton.LeftButton)
        assert said in panel.message.text()
    panel.rows[31].value.setValue(editor.ranges[31][1] + 5)
    assert "outside the corrected range" in panel.message.text()
    panel.rows[31].value.setValue(editor.ranges[31][0])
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
    panel.rows[3].dragging.emit(True)  # a handle is held: a quick 256 px render
    panel.rows[3].slider.setValue((lo, hi + 300))
    panel.rows[3].value.setValue(hi + 300)
    assert panel.corrected.wanted.size == 256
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
