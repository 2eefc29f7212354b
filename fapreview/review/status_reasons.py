"""Why a candidate or a sample has its status: the policy's reading, in one line, where the status
is shown ("approved: sample 2 approved by anna (majority)").

A candidate with one approved and one rejected sample is approved, and a sample without a verdict
of its own follows its candidate (:mod:`fapreview.review.policy`); without the reading an expert
sees "approved" and cannot tell whose verdict made it so. Samples are counted from 1.
"""

from __future__ import annotations

from collections.abc import Iterable

from .policy import AtLeast, Majority, Policy, Unanimous
from .records import CandidateDetail, Target, VerdictRow

#: What each verdict reads as in a reading.
_DONE = {"approve": "approved", "reject": "rejected", "skip": "skipped"}


def rule_text(policy: Policy) -> str:
    """What ``policy`` asks for an approval, in words."""
    if isinstance(policy, Majority):
        return "at least one approval and more approvals than rejections"
    if isinstance(policy, Unanimous):
        return "at least one approval and no rejection"
    if isinstance(policy, AtLeast):
        return f"at least {policy.k} approvals"
    return policy.name


def _names(names: Iterable[str]) -> str:
    ordered = sorted(set(names))
    return ordered[0] if len(ordered) == 1 else f"{', '.join(ordered[:-1])} and {ordered[-1]}"


def evidence(rows: Iterable[VerdictRow]) -> str:
    """``approved by anna and bob, rejected by carl``: the current verdicts on one target."""
    by_verdict: dict[str, list[str]] = {}
    for row in rows:
        if row.verdict:
            by_verdict.setdefault(row.verdict, []).append(row.reviewer)
    return ", ".join(f"{_DONE[v]} by {_names(by_verdict[v])}"
                     for v in ("approve", "reject", "skip") if v in by_verdict)


def _on(detail: CandidateDetail, target: Target) -> list[VerdictRow]:
    return [v for v in detail.current if v.target == target]


def _samples_evidence(detail: CandidateDetail, status: str) -> list[str]:
    """``sample 2 approved by anna`` for each sample decided on its own with ``status``."""
    out = []
    for s in detail.samples:
        if s.own_status == status:
            verdict = {"approved": "approve", "rejected": "reject"}[status]
            names = [v.reviewer for v in _on(detail, s.target) if v.verdict == verdict]
            out.append(f"sample {s.index + 1} {status} by {_names(names)}")
    return out


def candidate_reading(detail: CandidateDetail, policy: Policy) -> str:
    """Why the candidate has its status under ``policy``."""
    row = detail.row
    own = evidence(_on(detail, row.target))
    if row.own_status != "pending":
        return f"{row.status}: {own} ({policy.name})"
    approved = _samples_evidence(detail, "approved")
    rejected = _samples_evidence(detail, "rejected")
    if row.status == "approved":
        return f"{row.status}: {'; '.join(approved)} ({policy.name})" + \
            "".join(f"; {r}" for r in rejected)
    parts = ([f"{own}, which is not {rule_text(policy)}"] if own else []) + rejected
    if not parts:
        return "pending: no verdict yet"
    return f"pending: {'; '.join(parts)} ({policy.name})"


def sample_reading(detail: CandidateDetail, index: int, policy: Policy) -> str:
    """Why sample ``index`` (0-based, as stored) has its status: its own verdicts, or else those
    on its candidate as a whole, which it follows."""
    sample = next(s for s in detail.samples if s.index == index)
    own = evidence(_on(detail, sample.target))
    if sample.own_status != "pending":
        return f"{sample.status}: {own} ({policy.name})"
    on_candidate = evidence(_on(detail, detail.row.target))
    if detail.row.own_status != "pending":
        return f"{sample.status}: follows its candidate, {on_candidate} ({policy.name})"
    said = "; ".join(p for p in (own, on_candidate and f"on its candidate {on_candidate}") if p)
    if not said:
        return "pending: no verdict on it or on its candidate as a whole"
    return f"pending: {said}, which is not {rule_text(policy)} ({policy.name})"


def reading(detail: CandidateDetail, sample_index: int | None, policy: Policy) -> str:
    """The reading of the candidate (``sample_index`` None) or of one of its samples."""
    if sample_index is None:
        return candidate_reading(detail, policy)
    return sample_reading(detail, sample_index, policy)
