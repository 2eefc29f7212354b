"""Reviewers' comments as people read them: in the export's ``summary.csv`` and in the app.

A comment is stored with the verdict it explains (``verdicts.comment``); these functions only pick
and word them. Samples are counted from 1, as everywhere people read them.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from ..core.review_terms import Target
from .records import CandidateDetail, SampleRow, VerdictRow


@dataclass(frozen=True)
class Comment:
    """One comment: who, on what (``target``), with which verdict, when."""

    reviewer: str
    target: Target
    verdict: str | None
    text: str
    created: str
    #: its verdict was undone later (in the rows it was read from)
    undone: bool = False

    @property
    def on(self) -> str:
        """``candidate`` or ``sample 2``."""
        index = self.target.sample_index
        return "candidate" if index is None else f"sample {index + 1}"

    def __str__(self) -> str:
        return f"{self.reviewer} ({self.verdict or 'undone'}, {self.on}): {self.text}"


def comments_of(rows: Iterable[VerdictRow]) -> list[Comment]:
    """Every verdict row's comment, oldest first (rows without one left out), each saying whether
    an undo among ``rows`` took its verdict back."""
    ordered = sorted(rows, key=lambda r: r.id)
    undone = {r.undoes for r in ordered if r.action == "undo"}
    return [Comment(r.reviewer, r.target, r.verdict, r.comment, r.created, r.id in undone)
            for r in ordered if r.comment]


def summary_comments(detail: CandidateDetail, sample: SampleRow) -> str:
    """The comments behind an exported sample: those of each reviewer's current verdict on the
    candidate and on this sample, oldest first, in one CSV cell."""
    targets = (detail.row.target, sample.target)
    return " | ".join(str(c) for c in comments_of(v for v in detail.current if v.target in targets))
