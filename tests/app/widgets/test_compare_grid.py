"""The compare grid widget over its Qt-free pages, both ways (the ndv habit): the model's page and
cells reach the widgets, and the widgets' spin boxes and page buttons reach the model."""

from __future__ import annotations

from PySide6.QtCore import Qt

from fapreview.app.model.compare import ComparePages
from fapreview.app.model.controller import ReviewController
from fapreview.app.widgets.compare_grid import CompareGrid
from fapreview.core.generate import Options, Request


def test_grid_shows_the_page_and_turns_it(qtbot, store, lexicon, library):
    c = ReviewController(lexicon, library, store, "rev")
    c.generate(Request("suspicious", options=Options(samples=7)))
    pages = ComparePages(c, rows=2, cols=2)
    grid = CompareGrid(pages)
    qtbot.addWidget(grid)
    grid.refresh()
    # model -> widgets
    assert (grid.rows.value(), grid.cols.value()) == (2, 2) and len(grid.cells) == 4
    assert [cell.target for cell in grid.cells] == pages.targets()
    assert grid.cells[0].caption.text() == pages.cells()[0].caption
    assert grid.title.text() == pages.title()
    # widgets -> model
    with qtbot.waitSignal(grid.keysChanged):
        qtbot.mouseClick(grid.next_page, Qt.MouseButton.LeftButton)
    assert pages.page == 1
    visible = [cell.target for cell in grid.cells if cell.target is not None]
    assert visible == pages.targets() and len(visible) == 3
    assert grid.keys() == pages.keys()
    grid.cols.setValue(3)
    assert (pages.rows, pages.cols) == (2, 3) and len(grid.cells) == 6
    assert pages.page == 0  # the current sample (the first) is on the first page
