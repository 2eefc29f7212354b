"""What the review window says about a face: its status as this reviewer may see it (no
peeking, :mod:`.blinding`), the policy's reading of it, its comments, and the header above the
render.

A mixin of :class:`~.controller.ReviewController`, which owns the attributes used here
(``statuses``, ``lead_view``, ``reviewer``, ``store``, ``link``, ``_notes``, ``_by_id``,
``targets``, ``cannot_show``, ``player``): the controller decides, this module words.
"""

from __future__ import annotations

from typing import Any

from ...core.players import filled_by_xface
from .blinding import HIDDEN, family, is_revealed, shown_notes, status_text
from .comments import history_text, latest_line
from .ports import CandidateNotes, StoreOffline, Target, TargetStatus


class Describing:
    """Statuses as shown, readings, comments and the header (see the module's docstring)."""

    def set_lead_view(self, on: bool) -> None:
        """Show every status and verdict (the lead), or only what this reviewer has judged."""
        self.lead_view = bool(on)
        self.touched = None  # every shown status may change, not only the last verdict's
        self._changed("statuses", "position")

    def status(self, target: Target) -> TargetStatus:
        """The target's status as this reviewer may see it: ``hidden`` until they have judged it
        (no peeking, :mod:`.blinding`), unless the lead view is on."""
        st = self.statuses.get(target, TargetStatus())
        if self.lead_view or is_revealed(self.statuses, self._by_id.get(target[0]), target):
            return st
        return TargetStatus(st.mine, HIDDEN)

    def shown_touched(self) -> set[Target] | None:
        """The targets whose shown status may have changed since the last change (None: any):
        those touched and, hidden statuses being revealed by a verdict, their candidates'."""
        return None if self.touched is None else family(self.touched, self._by_id)

    def describe_current(self) -> str:
        """A line above the render: which candidate and sample, and its status."""
        cand, target = self.current_candidate, self.current_target
        if cand is None or target is None:
            return "No candidate yet: pick a word or a point on the wheel and press Generate."
        n = self.position + 1  # the current target's place, without a search
        sample = self.current_sample
        which = f"sample {sample.index + 1} of {len(cand.samples)}" if sample else "centre of ranges"
        st = self.status(target)
        mine = st.mine or "not judged"
        return (f"{cand.label} — {which} — yours: {mine} — {self.status_reason(target)} "
                f"({n}/{len(self.targets)})")

    def notes(self, candidate_id: Any) -> CandidateNotes:
        """Why the candidate and its samples have their status, and their comments: read from the
        store once per candidate until the statuses change (a verdict, an undo, a reload)."""
        if candidate_id not in self._notes:
            cand = self._by_id.get(candidate_id)
            if self.store is None or cand is None or self.link.down is not None:
                return CandidateNotes()  # nothing to read them from now: read when it is back
            try:
                notes = self.store.candidate_notes(candidate_id, [s.id for s in cand.samples])
            except StoreOffline as err:
                self._went_away(err)
                return CandidateNotes()
            self._notes[candidate_id] = notes
        return self._notes[candidate_id]

    def shown_notes(self, candidate_id: Any) -> CandidateNotes:
        """:meth:`notes` as this reviewer may see them: without the readings of what they have
        not judged and without others' comments on it (no peeking), unless the lead view is on."""
        notes = self.notes(candidate_id)
        if self.lead_view:
            return notes
        cand = self._by_id.get(candidate_id)
        keys = family({(candidate_id, None)}, self._by_id)
        return shown_notes(notes, self.reviewer,
                           {t for t in keys if is_revealed(self.statuses, cand, t)})

    def status_reason(self, target: Target) -> str:
        """The policy's reading of the target's status ("approved: sample 2 approved by anna
        (majority)")."""
        return (self.shown_notes(target[0]).reasons.get(target)
                or f"status: {status_text(self.status(target).status)}")

    def describe(self, target: Target) -> str:
        """A target as people name it: "depressed · fear0+sadness0, sample 2" (samples counted
        from 1, the candidate by its label, never by a database id)."""
        cand = self._by_id.get(target[0])
        if cand is None:
            return "a candidate no longer listed"
        sample = next((s for s in cand.samples if s.id == target[1]), None)
        return f"{cand.label}, " + (f"sample {sample.index + 1}" if sample else "the candidate")

    def header_tooltip(self) -> str:
        """The header's tooltip: every comment stored on the current candidate and its samples."""
        cand = self.current_candidate
        return "" if cand is None else history_text(self.shown_notes(cand.id).comments)

    def header(self) -> str:
        """The text above the render: :meth:`describe_current`, and the FAPs of the current
        candidate that this head cannot show (they are marked in the table, never dropped)."""
        text = self.describe_current()
        cand = self.current_candidate
        hidden = sorted(f for f in (cand.faps if cand else ()) if f in self.cannot_show)
        if hidden:
            text += ("\nThis head cannot show FAP " + ", ".join(map(str, hidden))
                     + " (marked in the table)")
        target = self.current_target
        if self.player == "xface" and target is not None:
            filled = filled_by_xface(self.sample_values(target))
            text += "\nAs Xface shows it: " + (", ".join(
                f"FAP {f} from {p}" for f, p in filled.items()) or "no lip FAP filled") + \
                " (Xface fills a lip FAP that is 0 from its partner)"
        latest = latest_line(self.shown_notes(cand.id).comments) if cand is not None else ""
        return text + (f"\n{latest}" if latest else "")
