"""Who reads, for the commands that show the review (``review list``, ``show``, ``history``,
``export``, ``study list``, ``status``, ``report``): no peeking (:mod:`fapreview.review.sight`).

The reader is the reviewer named by ``--reviewer`` or ``$FAPREVIEW_REVIEWER``; on a server, the
connecting role unless another is named (a reviewer's role may name itself only, and a role that is
no reviewer, the database's owner or a superuser, reads everything as it is). A reader sees other
reviewers' verdicts, comments and tallies only on what they have judged, a study's intended words
once they have answered it blind, and the other answers once they have finished it. ``--all`` is
the lead's view, everything: recorded (who and when) before it is shown, and on a server a lead's
role's only. On a file, where nobody is named, the command refuses and says how to name someone:
a file has no roles to fall back on.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable
from dataclasses import dataclass

from ..core.blinding import HIDDEN
from ..core.errors import FapreviewError
from ..core.review_terms import Target
from ..review.records import VerdictRow
from ..review.store import Store
from .db_cmds import REVIEWER_ENV, named_reviewer

HIDDEN_TEXT = f"{HIDDEN} until you judge it (--all: the lead's view)"


def reader(store: Store, args: argparse.Namespace, queue_owner: str | None = None) -> Store:
    """``store`` as the command's reader sees it (see the module's docstring); ``queue_owner``:
    the reviewer a ``--todo`` listing is the queue of, the reader when nobody else is named."""
    named = named_reviewer(args) or queue_owner
    rights = store.rights
    if rights.role is not None:
        if named is None and not rights.judges:
            return store  # the owner or a superuser: no reviewer, so nothing to blind
        named = named or rights.role
    if getattr(args, "all", False):
        return store.as_lead(named) if named and rights.judges else store
    if named is None:
        raise FapreviewError(f"whose view is this? --reviewer NAME (or ${REVIEWER_ENV}) shows what "
                             "that reviewer may see; --all shows everything (the lead's view, "
                             "recorded)")
    return store.as_reviewer(named)


def wants_lead_view(args: argparse.Namespace) -> bool:
    """``--all`` records that the lead's view was shown, so the command opens the store to write."""
    return bool(getattr(args, "all", False))


def add_all_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--all", action="store_true",
                   help="the lead's view: every verdict, status and answer, also of what the "
                        "reviewer has not judged yet (recorded; on a server a lead's role only)")


@dataclass(frozen=True)
class View:
    """What one reader may see (``shown`` None: everything)."""

    name: str | None
    shown: frozenset[Target] | None

    @classmethod
    def of(cls, store: Store) -> View:
        return cls(store.viewer, store.revealed())

    def sees(self, target: Target) -> bool:
        """May the status of ``target`` and others' verdicts on it be shown?"""
        return self.shown is None or Target.parse(target) in self.shown

    def history(self, rows: Iterable[VerdictRow]) -> list[VerdictRow]:
        """The log as this reviewer may see it: their own rows, and others' on what they judged
        (the store read no more than that already)."""
        return [v for v in rows if self.shown is None or v.reviewer == self.name or self.sees(v.target)]


#: The lead's view, or nobody's: everything shown.
EVERYTHING = View(None, None)


#: The lead's view, or nobody's: everything shown.
EVERYTHING = View(None, None)


def hidden_note(count: int, what: str = "candidates") -> str:
    return (f"{count} {what}: the status and others' verdicts stay hidden until you judge them "
            "(--all: the lead's view)")

