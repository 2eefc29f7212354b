"""No peeking in the review window: until the reviewer has judged a candidate or sample, its
status (which sums up the other reviewers' verdicts) is shown as hidden everywhere the window
shows one: the candidate list, its filters, the header, the compare grid and the FAP table's
tooltips. The lead view (View > Lead view) shows everything. The rule itself is the core's
(:mod:`fapreview.core.blinding`), which the command line applies too."""

from __future__ import annotations

from collections.abc import Mapping

from ...core.blinding import HIDDEN, revealed
from .ports import Target, TargetStatus

__all__ = ["HIDDEN", "HIDDEN_TEXT", "blinded", "status_text"]

#: The header's and tooltips' words for a hidden status.
HIDDEN_TEXT = "hidden until you judge it"


def blinded(statuses: Mapping[Target, TargetStatus], lead_view: bool) -> dict[Target, TargetStatus]:
    """``statuses`` as this reviewer may see them: a status they may not see yet becomes
    ``"hidden"`` (their own verdict stays)."""
    if lead_view:
        return dict(statuses)
    shown = revealed({t: s.mine for t, s in statuses.items()})
    return {t: s if t in shown else TargetStatus(s.mine, HIDDEN) for t, s in statuses.items()}


def status_text(status: str) -> str:
    """A status in words, for the header and the tooltips."""
    return HIDDEN_TEXT if status == HIDDEN else status
