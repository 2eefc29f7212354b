"""What ``review list``, ``show`` and ``history`` show a reviewer: no peeking
(:mod:`fapreview.core.blinding`). A reviewer named by ``--reviewer`` or ``$FAPREVIEW_REVIEWER``
(or implied by ``--todo``, which lists "my" queue) sees other reviewers' verdicts and the status of
a candidate or sample only once they have judged it; ``--all`` is the lead's view, everything.

With no reviewer named, the listing is the overview a lead or a script reads (everything, as
before): a panel member sets ``$FAPREVIEW_REVIEWER``, which every verdict needs anyway.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Iterable
from dataclasses import dataclass

from ..core.blinding import HIDDEN, revealed
from ..review.policy import Policy
from ..review.records import Target, VerdictRow
from ..review.store import Store
from .db_cmds import REVIEWER_ENV

HIDDEN_TEXT = f"{HIDDEN} until you judge it (--all: the lead's view)"


def viewer(args: argparse.Namespace, queue_owner: str | None = None) -> str | None:
    """Whose view this is: None for the whole view (``--all``, or nobody named)."""
    if getattr(args, "all", False):
        return None
    return getattr(args, "reviewer", None) or os.environ.get(REVIEWER_ENV) or queue_owner


@dataclass(frozen=True)
class View:
    """One reviewer's view of the review (``shown`` None: everything)."""

    name: str | None
    shown: frozenset[Target] | None

    @classmethod
    def of(cls, store: Store, name: str | None, policy: Policy | None = None) -> View:
        if name is None:
            return cls(None, None)
        statuses = store.statuses(name, policy)
        return cls(name, revealed({t: s.mine for t, s in statuses.items()}))  # type: ignore[arg-type]

    def sees(self, target: Target) -> bool:
        """May the status of ``target`` and others' verdicts on it be shown?"""
        return self.shown is None or Target.parse(target) in self.shown

    def history(self, rows: Iterable[VerdictRow]) -> list[VerdictRow]:
        """The log as this reviewer may see it: their own rows, and others' on what they judged."""
        return [v for v in rows if self.shown is None or v.reviewer == self.name or self.sees(v.target)]


#: The lead's view, or nobody's: everything shown.
EVERYTHING = View(None, None)


def hidden_note(count: int, what: str = "candidates") -> str:
    return (f"{count} {what}: the status and others' verdicts stay hidden until you judge them "
            "(--all: the lead's view)")
