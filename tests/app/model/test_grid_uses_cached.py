"""The compare grid uses the renders at hand: after a generation the background has rendered
every sample at the review's size, so the grid's cells show those, scaled, instead of waiting for
renders of their own size."""

from __future__ import annotations

from fapreview.app.model.compare import ComparePages


def test_cells_show_the_reviews_renders_when_only_those_are_at_hand(controller):
    pages = ComparePages(controller)
    assert {k.size for k in pages.keys()} == {256}  # nothing said about a cache
    at_hand = {controller.plan.key_for(t) for t in controller.targets}  # the batch's 512 px renders
    pages.is_cached = at_hand.__contains__
    assert pages.keys() == [controller.plan.key_for(t) for t in pages.targets()]
    assert [cell.key for cell in pages.cells()] == pages.keys()
    own = pages.keys()[0]
    small = controller.plan.key_for(pages.targets()[0], size=256)
    at_hand.add(small)  # once the cell's own size is there, it is used
    assert pages.keys()[0] == small and own.size == 512
    pages.is_cached = lambda key: False  # nothing at hand: the cell's own size is rendered
    assert {k.size for k in pages.keys()} == {256}
