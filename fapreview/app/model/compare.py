"""What the compare grid shows: the samples of the current candidate, a page of rows x cols at a
time, each with its caption, its reviewer's verdict and its render key.

Paging lives here, not in the widget, so that which samples are on screen (and so which renders
are wanted) is decided and tested without Qt; the grid only draws :meth:`ComparePages.cells`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ...core.review_terms import Target, Verdict
from .controller import ReviewController
from .ports import RenderKey


@dataclass(frozen=True)
class CompareCell:
    """One face of the grid: ``current`` when the keyboard's verdicts apply to it."""

    target: Target
    caption: str
    mine: Verdict | None
    current: bool
    key: RenderKey
    #: the cell shows its sample's difference from the range centres (a heat map), not the face
    difference: bool = False
    #: the sample's review status, or "hidden" until this reviewer has judged it (no peeking)
    status: str = ""


class ComparePages:
    """The grid's shape and page over the controller's current candidate."""

    def __init__(self, controller: ReviewController, rows: int = 3, cols: int = 3) -> None:
        self.controller = controller
        self.rows = rows
        self.cols = cols
        self.page = 0
        self.differences: set[Target] = set()  # the cells toggled to their difference map
        #: A verdict moves the selection on to the next face (a setting; off: it stays where the
        #: reviewer put it, so "Right, A, Right, R" judges the faces they meant).
        self.advance = False
        #: Whether a render is at hand (the window's render queue, memory or the store's cache):
        #: a cell then shows the review's render of its sample, scaled, rather than wait for one
        #: of its own size (after a generation the background has rendered every sample at the
        #: review's size, and the grid's first page would otherwise be "Rendering..." for seconds).
        self.is_cached: Callable[[RenderKey], bool] | None = None

    @property
    def cell_count(self) -> int:
        return self.rows * self.cols

    @property
    def cell_size(self) -> int:
        """Render size of a cell: big enough for the cell on screen, from a few fixed sizes so the
        cache is shared between grid shapes."""
        longest = max(self.rows, self.cols)
        return 384 if longest <= 2 else 256 if longest <= 4 else 128

    def set_shape(self, rows: int, cols: int) -> None:
        """A new grid shape starts again on the page of the current sample."""
        self.rows, self.cols = rows, cols
        self.page = 0
        self.follow()

    def turn(self, delta: int) -> bool:
        """Previous / next page, stopping at the ends; False when there is nothing to page
        through (no candidate yet)."""
        cand = self.controller.current_candidate
        if cand is None:
            return False
        pages = max(1, -(-max(len(cand.samples), 1) // self.cell_count))
        self.page = min(max(self.page + delta, 0), pages - 1)
        return True

    def follow(self) -> None:
        """Turn to the page that holds the current sample."""
        cand, current = self.controller.current_candidate, self.controller.current_target
        if cand is None or current is None or not cand.samples:
            return
        ids = [s.index for s in cand.samples]
        if current.sample_index in ids:
            self.page = ids.index(current.sample_index) // self.cell_count

    def neighbour(self, d_row: int, d_col: int) -> Target | None:
        """The sample the arrow keys select from the current one: one cell left or right, one
        row of the grid up or down, within the candidate (None past its first or last sample)."""
        cand, current = self.controller.current_candidate, self.controller.current_target
        if cand is None or current is None or not cand.samples:
            return None
        ids = [s.index for s in cand.samples]
        if current.sample_index not in ids:
            return None
        i = ids.index(current.sample_index) + d_row * self.cols + d_col
        return Target(cand.id, ids[i]) if 0 <= i < len(ids) else None

    def difference_from_centres_key(self, target: Target) -> RenderKey | None:
        """A cell's heat map of its sample's difference from its candidate's range centres (None
        for a candidate without samples, which shows its centres already)."""
        if target.sample_index is None:
            return None
        c = self.controller
        return RenderKey.of(c.plan.sample_values(target), c.display.view, self.cell_size, "difference",
                            base=c.plan.sample_values(target.candidate))

    def toggle_difference(self, target: Target) -> bool:
        """Show a cell's difference map instead of its face, or back; True when it shows it now
        (a candidate without samples has none to show)."""
        if target in self.differences or self.difference_from_centres_key(target) is None:
            self.differences.discard(target)
            return False
        self.differences.add(target)
        return True

    def targets(self) -> list[Target]:
        """The targets of the page on screen."""
        cand = self.controller.current_candidate
        if cand is None:
            return []
        all_targets = [Target(cand.id, s.index) for s in cand.samples] or [Target(cand.id)]
        start = self.page * self.cell_count
        return all_targets[start:start + self.cell_count]

    def key(self, target: Target) -> RenderKey:
        """A cell's render: its difference map when toggled; else of the cell's size, unless
        only the review's is at hand."""
        if target in self.differences:
            key = self.difference_from_centres_key(target)
            if key is not None:
                return key
        own = self.controller.plan.key_for(target, size=self.cell_size)
        if self.is_cached is not None and not self.is_cached(own):
            review = self.controller.plan.key_for(target)
            if self.is_cached(review):
                return review
        return own

    def keys(self) -> list[RenderKey]:
        """The renders the page on screen needs."""
        return [self.key(t) for t in self.targets()]

    def title(self) -> str:
        cand = self.controller.current_candidate
        if cand is None:
            return "Nothing to compare yet"
        approved = sum(1 for s in cand.samples
                       if self.controller.status(Target(cand.id, s.index)).mine == "approve")
        return f"{cand.label}: {len(cand.samples)} samples, {approved} approved by you"

    def cells(self) -> list[CompareCell]:
        """The faces of the page on screen, in reading order (fewer than the grid's cells on the
        last page)."""
        c = self.controller
        cand, current = c.current_candidate, c.current_target
        if cand is None:
            return []
        out = []
        for t in self.targets():
            s = cand.sample(t.sample_index)
            st = c.status(t)
            caption = (f"sample {s.index + 1} · {st.mine or 'not judged'}" if s is not None
                       else f"centre · {st.mine or 'not judged'}")
            out.append(CompareCell(t, caption, st.mine, t == current, self.key(t),
                                   t in self.differences, st.status))
        return out
