"""What the review window says about a face: its status as this reviewer may see it (no
peeking, :mod:`.blinding`), the policy's reading of it, its comments, and the header above the
render. The controller decides; this words what it decided."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field

from ...core.players import filled_by_xface
from ...core.review_terms import Target
from .blinding import family, shown_notes, status_text
from .catalog import Catalog
from .comments import history_text, latest_line
from .cursor import Cursor
from .display import Display
from .ports import CandidateItem, CandidateNotes
from .review_statuses import ReviewStatuses
from .store_session import StoreSession


@dataclass
class Wording:
    """The words of the review over its parts (``detail``: a candidate's details, through the
    store session; ``reviewer``: who is reviewing now)."""

    catalog: Catalog
    cursor: Cursor
    statuses: ReviewStatuses
    display: Display
    session: StoreSession
    detail: Callable[[int], CandidateItem | None]
    reviewer: Callable[[], str | None]
    #: candidate id -> its notes (readings and comments), read once per candidate shown
    _notes: dict[int, CandidateNotes] = field(default_factory=dict)
    #: A line about one face, shown while it is on screen ("Undone: your approve of ...").
    note: tuple[Target, str] | None = None

    def forget(self, candidate_ids: Iterable[int] | None = None) -> None:
        """Read these candidates' notes again when next shown (None: every candidate's): their
        statuses changed."""
        if candidate_ids is None:
            self._notes.clear()
        else:
            for cid in candidate_ids:
                self._notes.pop(cid, None)

    def notes(self, candidate_id: int) -> CandidateNotes:
        """Why the candidate and its samples have their status, and their comments: read from the
        store once per candidate until the statuses change (none while it is out of reach)."""
        if candidate_id not in self._notes:
            summary = self.catalog.by_id.get(candidate_id)
            if summary is None or not self.session.reachable:
                return CandidateNotes()  # nothing to read them from now: read when it is back
            indexes = [s.index for s in summary.samples]
            read = self.session.call(lambda store: store.candidate_notes(candidate_id, indexes),
                                     None)
            if read is None:
                return CandidateNotes()
            self._notes[candidate_id] = read
        return self._notes[candidate_id]

    def shown_notes(self, candidate_id: int) -> CandidateNotes:
        """:meth:`notes` as this reviewer may see them: without the readings of what they have
        not judged and without others' comments on it (no peeking), unless the lead view is on."""
        notes = self.notes(candidate_id)
        if self.statuses.lead_view:
            return notes
        keys = family({Target(candidate_id)}, self.catalog.by_id)
        return shown_notes(notes, self.reviewer(), {t for t in keys if self.statuses.revealed(t)})

    def status_reason(self, target: Target) -> str:
        """The policy's reading of the target's status ("approved: sample 2 approved by anna
        (majority)")."""
        return (self.shown_notes(target.candidate_id).reasons.get(target)
                or f"status: {status_text(self.statuses.shown(target).status)}")

    def describe(self, target: Target) -> str:
        """A target as people name it: "depressed · fear0+sadness0, sample 2" (samples counted
        from 1, the candidate by its label, never by a database id)."""
        summary = self.catalog.by_id.get(target.candidate_id)
        if summary is None:
            return "a candidate no longer listed"
        shown = target.sample_index is not None and target.sample_index < len(summary.samples)
        return f"{summary.label}, " + (f"sample {target.number}" if shown else "the candidate")

    def describe_current(self) -> str:
        """A line above the render: which candidate and sample, and its status."""
        target = self.cursor.current
        cand = None if target is None else self.detail(target.candidate_id)
        if cand is None or target is None or self.cursor.position is None:
            return "No candidate yet: pick a word or a point on the wheel and press Generate."
        sample = cand.sample(target.sample_index)
        which = f"sample {sample.index + 1} of {len(cand.samples)}" if sample else "centre of ranges"
        mine = self.statuses.mine(target) or "not judged"
        return (f"{cand.label} — {which} — yours: {mine} — {self.status_reason(target)} "
                f"({self.cursor.position + 1}/{len(self.cursor.targets)})")

    def header_tooltip(self) -> str:
        """The header's tooltip: every comment stored on the current candidate and its samples."""
        target = self.cursor.current
        return "" if target is None else history_text(
            self.shown_notes(target.candidate_id).comments)

    def header(self, values: Callable[[Target], Mapping[int, int]]) -> str:
        """The text above the render: :meth:`describe_current`, the FAPs of the current candidate
        that this head cannot show (they are marked in the table, never dropped), what Xface
        fills in when the faces are drawn as it shows them (``values``: a target's values as
        stored), the :attr:`note` about this face, and the latest comment."""
        text = self.describe_current()
        target = self.cursor.current
        cand = None if target is None else self.detail(target.candidate_id)
        if cand is None or target is None:
            return text
        hidden = sorted(f for f in cand.faps if f in self.display.cannot_show)
        if hidden:
            text += ("\nThis head cannot show FAP " + ", ".join(map(str, hidden))
                     + " (marked in the table)")
        if self.display.player == "xface":
            filled = filled_by_xface(values(target))
            text += "\nAs Xface shows it: " + (", ".join(
                f"FAP {f} from {p}" for f, p in filled.items()) or "no lip FAP filled") + \
                " (Xface fills a lip FAP that is 0 from its partner)"
        latest = latest_line(self.shown_notes(cand.id).comments)
        if self.note is not None and self.note[0] == target:
            text += f"\n{self.note[1]}"
        return text + (f"\n{latest}" if latest else "")
