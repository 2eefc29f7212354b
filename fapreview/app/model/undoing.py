"""Which verdict Ctrl+Z would undo, said before it does: the reviewer's latest verdict that is not
undone yet, wherever it was given (this window, another window, the command line, yesterday),
which the store tells (:meth:`~.ports.StorePort.next_undo`).

Without this, an undo in the window took back whatever verdict was the reviewer's latest, said
only "undid your verdict" in the status bar, and a Ctrl+Z meant for an edit undid a command-line
approval of twenty minutes before. The window now names the verdict (what, on which face, when),
and asks first when it was not given in this window; the verdicts given here are known by their
acts' UUIDs, which the store keeps with them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime, timezone

from ...core.errors import FapreviewError
from ...core.review_terms import Target, Verdict
from .store_session import StoreSession


@dataclass(frozen=True)
class PendingUndo:
    """What an undo would take back now: a verdict on ``target`` (its store id ``verdict_id``, None
    for one kept while the store is out of reach), or, ``target`` None, the latest verdict the
    store will name once it is back. ``here``: given in this window."""

    target: Target | None
    verdict: Verdict | None = None
    comment: str | None = None
    time: str | None = None
    here: bool = True
    verdict_id: int | None = None


@dataclass
class Undoing:
    """The undos of one window over its ``session``'s store, for the reviewer ``reviewer()``."""

    session: StoreSession
    reviewer: Callable[[], str | None]
    #: The UUIDs of the verdicts given in this window (the acts' own, stored with them).
    given: set[str] = field(default_factory=set)

    def pending(self) -> PendingUndo | None:
        """What an undo would take back now (None: nothing is left to undo)."""
        name = self.reviewer()
        if name is None or self.session.store is None:
            return None
        if self.session.reachable:
            row = self.session.call(lambda store: store.next_undo(name), None)
            if row is not None:
                return PendingUndo(row.target, row.verdict, row.comment, row.time,
                                   row.uuid in self.given, row.id)
            if self.session.reachable:
                return None
        for act in reversed(self.session.outbox.acts):  # out of reach: what the window holds
            if act.reviewer == name:
                if act.kind == "verdict" and not act.tried:
                    return PendingUndo(act.target, act.verdict, act.comment)
                break
        return PendingUndo(None)

    def still(self, told: PendingUndo | None) -> PendingUndo | None:
        """``told`` (the verdict the reviewer was told an undo would take back) if it still is
        the one; without it, the one it is now. Another by now (given meanwhile elsewhere) is
        refused: the reviewer is to be told again."""
        now = self.pending()
        if told is not None and told.verdict_id is not None and (
                now is None or now.verdict_id != told.verdict_id):
            raise FapreviewError("your latest verdict is another one by now (given meanwhile "
                                 "elsewhere): nothing was undone; Ctrl+Z again says which")
        return told or now


def ago(time: str, now: datetime) -> str:
    """When a verdict was given (``time`` UTC, ISO 8601), as people say it."""
    try:
        then = datetime.fromisoformat(time)
    except ValueError:
        return f"at {time}"
    if then.tzinfo is None:
        then = then.replace(tzinfo=timezone.utc)
    seconds = (now - then).total_seconds()
    if seconds < 60:
        return "just now"
    size, unit = next((s, u) for s, u in ((86400, "day"), (3600, "hour"), (60, "minute"))
                      if seconds >= s)
    n = int(seconds // size)
    return f"{n} {unit}{'s' if n != 1 else ''} ago"


def undo_words(pending: PendingUndo, describe: Callable[[Target], str],
               now: datetime | None = None) -> str:
    """The verdict an undo takes back, in words: "your approve of depressed · fear0+sadness0,
    sample 2, given 20 minutes ago (not in this window), with the comment 'brows too high'"."""
    if pending.target is None:
        return "your latest verdict (the store names it once it is back)"
    text = f"your {pending.verdict or 'verdict'} of {describe(pending.target)}"
    if pending.time:
        text += f", given {ago(pending.time, now or datetime.now(timezone.utc))}"
    if not pending.here:
        text += " (not in this window)"
    if pending.comment:
        text += f", with the comment {pending.comment!r}"
    return text
