"""The window's geometry at 1280x860 (offscreen): the wheel's marker lands where it was clicked
after its caption changes, no two of its labels overlap, the compare grid's header fits, and the
FAP table fits without a sideways scroll bar."""

from __future__ import annotations

import json

from PySide6.QtCore import QPointF, QRect, Qt
from PySide6.QtWidgets import QApplication

from fapreview.core.generate import Options, Request


def settle(window) -> None:
    for _ in range(3):
        QApplication.processEvents()
    window.layout().activate()
    QApplication.processEvents()


def test_the_marker_lands_where_the_wheel_was_clicked(qtbot, make_window, store):
    window = make_window(store, None, reviewer="ann")
    window.resize(1280, 860)
    settle(window)
    wheel = window.form.wheel
    assert window.form.chosen.text() == "Nothing chosen yet"
    for word, (a, e) in (("depressed", (1.5, 2.5)), ("guilty", (-1.9, -0.6)), (None, (0.3, -2.9))):
        if word:  # a word's caption is long (two or three lines), a point's short
            window.form.set_term(word)
            settle(window)
        click = wheel.to_screen(a, e).toPoint()
        before = wheel.mapTo(window, click)
        qtbot.mouseClick(wheel, Qt.MouseButton.LeftButton, pos=click)
        settle(window)  # the caption now says which pair, on two lines
        marker = wheel.mapTo(window, wheel.to_screen(*window.form.point).toPoint())
        assert (marker - before).manhattanLength() <= 3, (a, e, before, marker)


def test_no_two_wheel_labels_overlap(qtbot, make_window, store):
    window = make_window(store, None, reviewer="bo")
    window.resize(1280, 860)
    settle(window)
    wheel = window.form.wheel
    window.form.set_term("suspicious")  # a selected word is drawn bold: wider
    rects = wheel.label_rects()
    assert len(rects) == len(wheel.points)  # every word and archetype is labelled
    for i, r in enumerate(rects):
        assert wheel.rect().contains(r.toAlignedRect()), (wheel.points[i].term, r)
        for j in range(i):
            assert not r.intersects(rects[j]), (wheel.points[i].term, wheel.points[j].term)
    dots = [wheel.to_screen(p.activation, p.evaluation) for p in wheel.points]
    for r in rects:  # nor does a label cover another point's dot
        assert sum(r.contains(d) for d in dots) == 0


def test_the_compare_header_fits(qtbot, make_window, store):
    window = make_window(store, None, reviewer="cy")
    window.resize(1280, 860)
    window.controller.generate(Request("disgusted", options=Options(samples=9)))
    window.toggle_compare()
    settle(window)
    title = window.grid.title
    text = title.text()
    assert "9 samples, 0 approved by you" in text
    needed = title.fontMetrics().boundingRect(QRect(0, 0, title.width(), 10_000),
                                              int(Qt.TextFlag.TextWordWrap), text)
    assert needed.width() <= title.width() and needed.height() <= title.height(), (needed, title.size())


def test_the_fap_table_fits_without_scrolling_sideways(qtbot, make_window, store, tmp_path):
    from fapreview.core.library import load_library

    lib = tmp_path / "ear.json"  # a FAP this head cannot show: the longest rule cell
    lib.write_text(json.dumps({"format": "fapreview-library", "version": 1, "profiles": [
        {"id": "sad-ear", "archetype": "sadness", "index": 0,
         "faps": {"3": [0, 200], "34": [-80, -20], "64": [-300, -200], "65": [10, 60]},
         "provenance": {"source": "a test profile with an ear FAP"}}]}))
    window = make_window(store, None, reviewer="dee", library_=load_library(lib))
    window.resize(1280, 860)
    window.controller.set_cannot_show({65: "this head has no ears that move"})
    window.controller.generate(Request("sad", options=Options(samples=1)))
    settle(window)
    assert window.size().toTuple() == (1280, 860)  # the window itself fits
    table = window.table
    assert table.rowCount() == 4
    assert table.horizontalScrollBar().maximum() == 0
    metrics = table.fontMetrics()
    for row in range(table.rowCount()):  # the numbers and names are whole, not cut
        for col in (0, 1, 2, 3):
            item = table.item(row, col)
            assert metrics.horizontalAdvance(item.text()) <= table.columnWidth(col), item.text()
    rule = table.item(3, 5)
    assert "not shown by this head" in rule.text()
    lines = metrics.boundingRect(QRect(0, 0, table.columnWidth(5) - 6, 10_000),
                                 int(Qt.TextFlag.TextWordWrap), rule.text())
    assert lines.height() <= table.rowHeight(3)  # the long rule wraps within its row
    assert QPointF(0, 0) == QPointF(table.horizontalScrollBar().value(), 0)
