"""The compare grid's state without Qt: which samples are on the page, paging, the shape, and what
each cell says and asks to render."""

from __future__ import annotations

from fapreview.app.model.compare import ComparePages
from fapreview.core.generate import Options, Request


def test_a_page_holds_the_current_candidates_samples(controller):
    c = controller
    pages = ComparePages(c)
    cand = c.current_candidate
    assert pages.targets() == [(cand.id, s.index) for s in cand.samples]
    assert pages.title() == f"{cand.label}: 3 samples, 0 approved by you"
    cells = pages.cells()
    assert [cell.current for cell in cells] == [True, False, False]
    assert [cell.caption for cell in cells] == [f"sample {i} · not judged" for i in (1, 2, 3)]
    assert pages.keys() == [cell.key for cell in cells]
    assert {k.size for k in pages.keys()} == {256}  # 3x3: mid-sized renders
    c.judge("approve")
    assert pages.title().endswith("1 approved by you")
    assert pages.cells()[0].caption == "sample 1 · approve" and pages.cells()[0].mine == "approve"
    assert pages.cells()[1].current


def test_paging_turns_stops_at_the_ends_and_follows_the_current_sample(store, lexicon, library):
    from fapreview.app.model.controller import ReviewController

    c = ReviewController(lexicon, library, store, "rev")
    c.generate(Request("suspicious", options=Options(samples=7)))
    pages = ComparePages(c, rows=2, cols=2)
    assert pages.cell_count == 4 and pages.cell_size == 384
    assert len(pages.targets()) == 4
    pages.turn(1)
    assert pages.page == 1 and len(pages.targets()) == 3  # the last page holds the rest
    pages.turn(1)
    assert pages.page == 1
    pages.turn(-5)
    assert pages.page == 0
    c.go(5)  # sample 6 of the first candidate
    pages.follow()
    assert pages.page == 1 and (c.current_target in pages.targets())
    pages.set_shape(1, 5)  # a new shape: back to the page of the current sample
    assert pages.page == 1 and pages.cell_size == 128 and len(pages.targets()) == 2


def test_nothing_to_compare_yet(store, lexicon, library):
    from fapreview.app.model.controller import ReviewController

    pages = ComparePages(ReviewController(lexicon, library, store, "rev"))
    assert pages.targets() == [] and pages.cells() == [] and pages.keys() == []
    assert pages.title() == "Nothing to compare yet"
    assert not pages.turn(1)
    assert pages.page == 0
