"""Every reduction in sight, on the real window with the real renderer: a request the head must
reduce is confirmed before it is stored (the box names the FAPs); the FAP table shows asked and
drawn values side by side with the reduced rows marked; the face on screen, the compare grid's
cells and the editor mark the reduced faces and list their FAPs. The expectations come from the
face's own :func:`fapreview.face.drawn.drawing` of the values on screen, not from numbers written
here: "terrified" (fear-1 samples at seed 0) is a request whose samples the head draws less."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QMessageBox
from test_review_flow import generate_word, key, wait_render

from fapreview.app.model.drawn_faces import LISTED
from fapreview.app.widgets.fap_table import ASKED, DRAWN
from fapreview.face.drawn import drawing

WORD = "terrified"


def confirm_box(qtbot, window):
    qtbot.waitUntil(lambda: "reduced" in window.dialogs and window.dialogs["reduced"].isVisible(),
                    timeout=60000)
    return window.dialogs["reduced"]


def test_a_reduced_request_is_confirmed_and_every_view_marks_it(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="ann")
    c = window.controller
    generate_word(qtbot, window, WORD, samples=2)
    box = confirm_box(qtbot, window)
    assert c.items == []  # nothing stored before the expert says yes
    box.button(QMessageBox.StandardButton.No).click()
    assert c.items == [] and not box.isVisible()

    qtbot.mouseClick(window.form.generate_button, Qt.MouseButton.LeftButton)  # the same request
    box = confirm_box(qtbot, window)
    text = box.text()
    box.button(QMessageBox.StandardButton.Yes).click()
    qtbot.waitUntil(lambda: len(c.items) > 0, timeout=20000)
    reduced_targets = [t for t in c.targets if drawing(dict(c.plan.sample_values(t))).short]
    assert reduced_targets, "the test needs a face the head reduces"
    c.go_to(reduced_targets[0])
    wait_render(qtbot, window, timeout=60000)

    values = dict(c.plan.sample_values(c.current_target))
    expected = drawing(values)
    short = [d for d in expected.faps.values() if d.short]
    for d in short[:LISTED]:  # the box named each FAP drawn less, with what is drawn
        assert f"{d.fap} ({d.asked} drawn as {d.drawn})" in text

    # the table: asked beside drawn, the reduced rows marked
    table = window.table
    qtbot.waitUntil(lambda: all(r.drawn is not None for r in table.rows_shown), timeout=60000)
    cand = c.current_candidate
    for i, fap in enumerate(sorted(cand.faps)):
        assert int(table.item(i, 0).text()) == fap
        assert table.item(i, ASKED).text() == str(values[fap])
        found = expected.faps.get(fap)
        drawn = found.drawn if found is not None else 0
        cell = table.item(i, DRAWN).text()
        assert cell.split()[0] == str(drawn)
        marked = found is not None and found.drawn != found.asked
        assert ("\u26a0" in cell) == marked
        if found is not None and marked:
            assert f"Asked {found.asked}, drawn {found.drawn}" in table.item(i, DRAWN).toolTip()
            assert table.item(i, 1).background().color().name() == "#fff3bf"

    # the face on screen: a marker and the list
    reduced = [d for d in expected.faps.values() if d.drawn != d.asked]
    face = window.face
    qtbot.waitUntil(lambda: len(face.reduced) == len(reduced), timeout=20000)
    assert face.marker.startswith(f"\u26a0 {len(reduced)} FAP")
    for d in reduced:
        assert any(line.startswith(f"FAP {d.fap} ") and f"drawn {d.drawn}" in line
                   for line in face.reduced if d.asked)
    assert "Drawn other than asked" in face.toolTip()
    shot = face.grab().toImage()  # the marker is painted: its colour at the top left
    assert shot.pixelColor(12, 12).name() == "#f59f00"

    # the compare grid: the cell of a reduced sample is marked too
    window.activateWindow()  # the confirmation box had the keyboard
    qtbot.waitUntil(window.isActiveWindow, timeout=5000)
    key(qtbot, window, Qt.Key.Key_G)
    grid = window.grid
    assert window.tabs.currentWidget() is grid
    qtbot.waitUntil(lambda: all(cell.face.showing_wanted for cell in grid.cells if cell.isVisible()),
                    timeout=60000)
    for cell in (x for x in grid.cells if x.isVisible()):
        want = drawing(dict(cell.face.key.values))
        qtbot.waitUntil(lambda cell=cell, want=want: len(cell.face.reduced) == len(
            [d for d in want.faps.values() if d.drawn != d.asked]), timeout=20000)
    assert any(cell.face.marker for cell in grid.cells if cell.isVisible())
    assert window.errors.messages == []


def test_the_editor_says_what_the_head_will_reduce_before_saving(qtbot, make_window, store, render):
    window = make_window(store, render, reviewer="bo")
    c = window.controller
    generate_word(qtbot, window, WORD, samples=1)
    confirm_box(qtbot, window).button(QMessageBox.StandardButton.Yes).click()
    qtbot.waitUntil(lambda: len(c.items) > 0, timeout=20000)
    c.go_to(next(t for t in c.targets if drawing(dict(c.plan.sample_values(t))).short))
    wait_render(qtbot, window, timeout=60000)
    window.activateWindow()  # the confirmation box had the keyboard
    qtbot.waitUntil(window.isActiveWindow, timeout=5000)
    key(qtbot, window, Qt.Key.Key_E)
    panel = window.editor
    qtbot.waitUntil(lambda: panel.corrected.showing_wanted, timeout=60000)
    expected = drawing(panel.editor.preview_values())
    short = [d for d in expected.faps.values() if d.short]
    qtbot.waitUntil(lambda: panel.reduced_note.text() != "", timeout=20000)
    for d in short[:LISTED]:
        assert f"{d.fap} ({d.asked} drawn as {d.drawn})" in panel.reduced_note.text()
    assert panel.corrected.marker != ""
