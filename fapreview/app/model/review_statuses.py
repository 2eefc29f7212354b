"""Where the review of each target stands, as this window knows it: every target's status with this
reviewer's own verdict, kept up to date a few targets at a time from what the store says changed
since a mark, and shown as no peeking allows (:mod:`.blinding`).

The statuses are kept as the store gives them and hidden at reading time, so that a verdict that
reveals a face needs no second read of the store.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ...core.review_terms import Target, TargetStatus, Verdict
from .blinding import HIDDEN, family, is_revealed
from .catalog import Catalog
from .ports import StatusDelta

_NONE = TargetStatus()


@dataclass
class ReviewStatuses:
    """Every target's status and this reviewer's verdict, over the candidates of ``catalog``."""

    catalog: Catalog
    #: target -> (this reviewer's latest verdict, the status over every reviewer)
    held: dict[Target, TargetStatus] = field(default_factory=dict)
    #: The targets whose status the latest change touched (None: any of them).
    touched: set[Target] | None = None
    #: The store's mark of what the statuses were read up to (opaque; None: nothing read).
    mark: Any = None
    #: The lead's view: every status shown, also of what this reviewer has not judged.
    lead_view: bool = False

    def replace(self, delta: StatusDelta | None) -> None:
        """Everything read again (another store, another reviewer, a reload)."""
        self.held = dict(delta.statuses) if delta is not None else {}
        self.mark = delta.mark if delta is not None else None
        self.touched = None

    def take(self, delta: StatusDelta) -> set[int] | None:
        """Take in what changed since the mark: the candidates whose statuses were read (None:
        all of them, ``delta`` replaced everything)."""
        self.mark = delta.mark
        if delta.everything:
            self.held, self.touched = dict(delta.statuses), None
            return None
        self.held.update(delta.statuses)
        self.touched = set(delta.statuses)
        return {t.candidate_id for t in delta.statuses}

    def show_kept(self, target: Target, verdict: Verdict | None,
                  before: TargetStatus | None = None) -> None:
        """Show an act kept for later as if stored (this reviewer's ``mine``; the overall
        status follows once it is sent), or, ``before`` given, as it was before it."""
        old = self.held.get(target, _NONE)
        self.held[target] = before if before is not None else TargetStatus(verdict, old.status)
        self.touched = {target}

    def mine(self, target: Target) -> Verdict | None:
        """This reviewer's own verdict on ``target``, which no peeking never hides."""
        return self.held.get(target, _NONE).mine

    def raw(self, target: Target) -> TargetStatus:
        """The status as the store gave it (the lead's view of it)."""
        return self.held.get(target, _NONE)

    def revealed(self, target: Target) -> bool:
        """Whether this reviewer may see ``target``'s status (no peeking, or the lead view)."""
        return self.lead_view or is_revealed(self.held, self.catalog.by_id.get(target.candidate_id),
                                             target)

    def shown(self, target: Target) -> TargetStatus:
        """The status as this reviewer may see it: ``hidden`` until they have judged it."""
        st = self.raw(target)
        return st if self.revealed(target) else TargetStatus(st.mine, HIDDEN)

    def shown_touched(self) -> set[Target] | None:
        """The targets whose shown status may have changed with the latest change (None: any):
        those touched and, since one verdict can reveal its candidate or every sample of it,
        the whole families of their candidates."""
        return None if self.touched is None else family(self.touched, self.catalog.by_id)
