"""No peeking in the review window: until the reviewer has judged a candidate or sample, its
status (which sums up the other reviewers' verdicts), the policy's reading of it and the other
reviewers' comments on it are hidden everywhere the window shows them: the candidate list, its
filters, the header and its tooltip, the compare grid and the FAP table's tooltips. The lead
view (View > Lead view) shows everything. The rule itself is the core's
(:mod:`fapreview.core.blinding`), which the command line applies too.

The controller keeps the statuses as the store gives them (they are updated a few at a time as
verdicts come in) and hides at reading time, so that a verdict that reveals a face needs no
second read of the store."""

from __future__ import annotations

from collections.abc import Mapping

from ...core.blinding import HIDDEN, candidate_revealed, sample_revealed
from ...core.review_terms import Target, TargetStatus
from .ports import CandidateNotes, CandidateSummary

__all__ = ["HIDDEN", "HIDDEN_TEXT", "family", "is_revealed", "shown_notes", "status_text"]

#: The header's and tooltips' words for a hidden status.
HIDDEN_TEXT = "hidden until you judge it"
_NONE = TargetStatus()


def is_revealed(statuses: Mapping[Target, TargetStatus], cand: CandidateSummary | None,
                target: Target) -> bool:
    """Whether the reviewer (whose verdicts are ``statuses``' ``mine``) may see ``target``'s
    status: two look-ups for a sample, one per sample for a candidate."""
    on_candidate = statuses.get(target.candidate, _NONE).mine
    if target.sample_index is not None:
        return sample_revealed(statuses.get(target, _NONE).mine, on_candidate)
    samples = cand.samples if cand is not None else ()
    return candidate_revealed(on_candidate, (statuses.get(Target(target.candidate_id, s.index),
                                                          _NONE).mine for s in samples))


def family(targets: set[Target], by_id: Mapping[int, CandidateSummary]) -> set[Target]:
    """``targets`` and every target of their candidates: one verdict can reveal its candidate
    (its last sample judged) or every sample of it (a verdict on the whole candidate)."""
    out = set(targets)
    for cid in {t.candidate_id for t in targets}:
        out.add(Target(cid))
        cand = by_id.get(cid)
        out.update(Target(cid, s.index) for s in (cand.samples if cand is not None else ()))
    return out


def shown_notes(notes: CandidateNotes, reviewer: str | None,
                revealed: set[Target]) -> CandidateNotes:
    """``notes`` without what the reviewer may not see yet: the readings of hidden targets and
    other reviewers' comments on them (their own comments always show)."""
    return CandidateNotes(
        {t: r for t, r in notes.reasons.items() if t in revealed},
        tuple(c for c in notes.comments
              if c.reviewer == reviewer or c.target is None or c.target in revealed))


def status_text(status: str) -> str:
    """A status in words, for the header and the tooltips."""
    return HIDDEN_TEXT if status == HIDDEN else status
