"""What the compare grid shows: the samples of the current candidate, a page of rows x cols at a
time, each with its caption, its reviewer's verdict and its render key.

Paging lives here, not in the widget, so that which samples are on screen (and so which renders
are wanted) is decided and tested without Qt; the grid only draws :meth:`ComparePages.cells`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from .ports import RenderKey, Target, Verdict

if TYPE_CHECKING:
    from .controller import ReviewController


@dataclass(frozen=True)
class CompareCell:
    """One face of the grid: ``current`` when the keyboard's verdicts apply to it."""

    target: Target
    caption: str
    mine: Verdict | None
    current: bool
    key: RenderKey
    #: the sample's review status, or "hidden" until this reviewer has judged it (no peeking)
    status: str = ""


class ComparePages:
    """The grid's shape and page over the controller's current candidate."""

    def __init__(self, controller: ReviewController, rows: int = 3, cols: int = 3) -> None:
        self.controller = controller
        self.rows = rows
        self.cols = cols
        self.page = 0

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
        ids = [s.id for s in cand.samples]
        if current[1] in ids:
            self.page = ids.index(current[1]) // self.cell_count

    def neighbour(self, d_row: int, d_col: int) -> Target | None:
        """The sample the arrow keys select from the current one: one cell left or right, one
        row of the grid up or down, within the candidate (None past its first or last sample)."""
        cand, current = self.controller.current_candidate, self.controller.current_target
        if cand is None or current is None or not cand.samples:
            return None
        ids = [s.id for s in cand.samples]
        if current[1] not in ids:
            return None
        i = ids.index(current[1]) + d_row * self.cols + d_col
        return (cand.id, ids[i]) if 0 <= i < len(ids) else None

    def difference_from_centres_key(self, target: Target) -> RenderKey | None:
        """A cell's heat map of its sample's difference from the range centres: needs a face
        render mode (the difference of two poses) that does not exist yet, so None (no fake)."""
        return None

    def targets(self) -> list[Target]:
        """The targets of the page on screen."""
        cand = self.controller.current_candidate
        if cand is None:
            return []
        all_targets: list[Target] = ([(cand.id, s.id) for s in cand.samples]
                                     if cand.samples else [(cand.id, None)])
        start = self.page * self.cell_count
        return all_targets[start:start + self.cell_count]

    def keys(self) -> list[RenderKey]:
        """The renders the page on screen needs."""
        c = self.controller
        return [c.key_for(t, size=self.cell_size) for t in self.targets()]

    def title(self) -> str:
        cand = self.controller.current_candidate
        if cand is None:
            return "Nothing to compare yet"
        approved = sum(1 for s in cand.samples
                       if self.controller.status((cand.id, s.id)).mine == "approve")
        return f"{cand.label}: {len(cand.samples)} samples, {approved} approved by you"

    def cells(self) -> list[CompareCell]:
        """The faces of the page on screen, in reading order (fewer than the grid's cells on the
        last page)."""
        c = self.controller
        cand, current = c.current_candidate, c.current_target
        if cand is None:
            return []
        by_id = {s.id: s for s in cand.samples}
        out = []
        for t in self.targets():
            s = by_id.get(t[1])
            mine = c.status(t).mine
            caption = (f"sample {s.index + 1} · {mine or 'not judged'}" if s is not None
                       else f"centre · {mine or 'not judged'}")
            out.append(CompareCell(t, caption, mine, t == current,
                                   c.key_for(t, size=self.cell_size), c.status(t).status))
        return out
