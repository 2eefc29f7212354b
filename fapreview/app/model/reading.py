"""Whose view of the review the window reads: the reviewer's own (no peeking, held by the store,
on a file as on a server: what the window shows and exports is what the store lets the reviewer
see), or the lead view (every status, verdict and comment, also of what the reviewer has not
judged).

The lead view is a lead's only: on a server a role in ``fapreview_lead``, on a file (no roles)
the reviewer who stored the review's first request; the store says who
(:meth:`~.ports.StorePort.lead_refusal`). The window asks before it turns it on, and the store
records each time it is turned on or off (who and when). A new reviewer or another review starts
with it off.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ...core.errors import FapreviewError
from .ports import StorePort
from .review_statuses import ReviewStatuses
from .store_session import StoreSession


@dataclass
class Reading:
    """The reading of one window over its ``session``'s store, for the reviewer ``reviewer()``;
    ``statuses.lead_view`` is whether the lead view is on."""

    session: StoreSession
    statuses: ReviewStatuses
    reviewer: Callable[[], str | None]

    @property
    def lead(self) -> bool:
        return self.statuses.lead_view

    def open(self, store: StorePort, name: str | None) -> tuple[str | None, FapreviewError | None]:
        """A review just opened, for the reviewer ``name``: registered (as the store spells
        them) and read as they may see it. (The reviewer, what went wrong): a read-only file
        opens all the same; a server that will not read as ``name`` (a reviewer's role reads as
        itself only) is read as its role, and the window has no reviewer until one is chosen."""
        problem = None
        if name is not None:
            try:
                name = store.ensure_reviewer(name) or name
            except FapreviewError as err:  # (a read-only file) the review opens all the same
                problem = err
        try:
            self.read_as(name)
        except FapreviewError as err:
            problem, name = problem or err, None
            self.read_as(None)
        return name, problem

    def read_as(self, name: str | None) -> None:
        """Read as the reviewer ``name`` sees the review, the lead view off (not recorded: a new
        reviewer or another store, which :meth:`end_lead` has recorded for the one before).
        Raises, with nothing changed in what is read, when the store may not read as ``name``."""
        store = self.session.store
        if store is not None:
            store.read_as(name)
        self.statuses.lead_view = False

    def lead_refusal(self) -> str | None:
        """Why the reviewer may not turn the lead view on (None: they lead this review)."""
        name = self.reviewer()
        if name is None:
            return "choose a reviewer first (File > Reviewer...): the lead view is a lead's"
        if self.session.store is None:
            return "no review database is open"
        away: str | None = "the review store is out of reach: the lead view waits for it"
        return self.session.call(lambda store: store.lead_refusal(name), away)

    def turn_lead(self, on: bool) -> bool:
        """Turn the lead view on (refused, with the store's reason, to a reviewer who is not a
        lead) or off; recorded by the store either way. Whether it changed."""
        if on == self.lead:
            return False
        name, store = self.reviewer(), self.session.store
        if on:
            why = self.lead_refusal()
            if why is not None:
                raise FapreviewError(why)
            assert name is not None and store is not None  # lead_refusal() says why not otherwise
            store.read_as(name, lead=True)
            self.statuses.lead_view = True
        else:
            self.end_lead()
        return True

    def end_lead(self) -> None:
        """The lead view off, recorded when it was on (before the reviewer or the store
        changes)."""
        name, store = self.reviewer(), self.session.store
        if self.lead and name is not None and store is not None:
            self.session.call(lambda s: s.end_lead_view(name), None)
        self.read_as(name)


def export_scope(reviewer: str | None, lead: bool) -> str:
    """What an export holds, for the export dialog: the lead's whole approved set, or what the
    reviewer may see."""
    if lead:
        return "The lead view: the whole approved set, every reviewer's verdicts."
    return (f"As {reviewer} sees the review: the faces approved among those {reviewer} has "
            "judged (the others' verdicts on the rest stay hidden until they are judged).")
