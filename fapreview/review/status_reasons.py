"""Why a candidate or a sample has its status: the policy's reading, in one line, where the status
is shown ("approved: sample 2 approved by anna (majority)").

A candidate with one approved and one rejected sample is approved, and a sample without a verdict
of its own follows its candidate (:mod:`fapreview.review.policy`); without the reading an expert
sees "approved" and cannot tell whose verdict made it so. Samples are counted from 1.

The readings are made from one candidate's verdict log alone (:meth:`Store.history`), which the
app reads once per candidate it shows: each reviewer's latest verdict per target, counted as the
store counts them, decided by the policy as the store decides.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from ..core.review_terms import Status, Target
from .policy import AtLeast, Majority, Policy, Tally, Unanimous, profile_status
from .records import CandidateDetail, VerdictRow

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


@dataclass(frozen=True)
class Judged:
    """One target's review: each reviewer's current verdict on it, and the policy's decision
    over them (its own status, before a sample follows its candidate)."""

    target: Target
    current: tuple[VerdictRow, ...]
    own: Status


def judged(history: Sequence[VerdictRow], policy: Policy) -> dict[Target, Judged]:
    """Target -> its review, for every target of the log (one candidate's, as a rule)."""
    latest: dict[tuple[str, Target], VerdictRow] = {}
    for row in sorted(history, key=lambda r: r.id):
        latest[(row.reviewer, row.target)] = row
    current: dict[Target, list[VerdictRow]] = {}
    for row in latest.values():
        if row.verdict:
            current.setdefault(row.target, []).append(row)
    out = {}
    for target, rows in current.items():
        counts = [sum(r.verdict == v for r in rows) for v in ("approve", "reject", "skip")]
        out[target] = Judged(target, tuple(rows), policy.status(Tally(*counts)))
    return out


def candidate_reading(candidate_id: int, reviews: dict[Target, Judged], policy: Policy) -> str:
    """Why the candidate has its status under ``policy``."""
    own = reviews.get(Target(candidate_id))
    samples = sorted((t.sample_index, j) for t, j in reviews.items()
                     if t.candidate_id == candidate_id and t.sample_index is not None)
    if own is not None and own.own != "pending":
        return f"{own.own}: {evidence(own.current)} ({policy.name})"
    decided = {s: [f"sample {i + 1} {s} by {_names(r.reviewer for r in j.current if r.verdict == v)}"
                   for i, j in samples if j.own == s]
               for s, v in (("approved", "approve"), ("rejected", "reject"))}
    if profile_status("pending", len(decided["approved"])) == "approved":
        return f"approved: {'; '.join(decided['approved'])} ({policy.name})" + \
            "".join(f"; {r}" for r in decided["rejected"])
    said = evidence(own.current) if own is not None else ""
    parts = ([f"{said}, which is not {rule_text(policy)}"] if said else []) + decided["rejected"]
    if not parts:
        return "pending: no verdict yet"
    return f"pending: {'; '.join(parts)} ({policy.name})"


def sample_reading(target: Target, reviews: dict[Target, Judged], policy: Policy) -> str:
    """Why a sample has its status: its own verdicts, or else those on its candidate as a whole,
    which it follows."""
    own = reviews.get(target)
    if own is not None and own.own != "pending":
        return f"{own.own}: {evidence(own.current)} ({policy.name})"
    whole = reviews.get(Target(target.candidate_id))
    on_candidate = evidence(whole.current) if whole is not None else ""
    if whole is not None and whole.own != "pending":
        return f"{whole.own}: follows its candidate, {on_candidate} ({policy.name})"
    said = "; ".join(p for p in (evidence(own.current) if own else "",
                                 on_candidate and f"on its candidate {on_candidate}") if p)
    if not said:
        return "pending: no verdict on it or on its candidate as a whole"
    return f"pending: {said}, which is not {rule_text(policy)} ({policy.name})"


def readings(candidate_id: int, sample_indices: Iterable[int], history: Sequence[VerdictRow],
             policy: Policy) -> dict[Target, str]:
    """The reading of the candidate and of each of its samples, from its verdict log."""
    reviews = judged(history, policy)
    out = {Target(candidate_id): candidate_reading(candidate_id, reviews, policy)}
    for index in sample_indices:
        out[Target(candidate_id, index)] = sample_reading(Target(candidate_id, index), reviews,
                                                          policy)
    return out


def reading(detail: CandidateDetail, sample_index: int | None, policy: Policy) -> str:
    """The reading of one candidate (``sample_index`` None) or of one of its samples."""
    found = readings(detail.row.id, [s.index for s in detail.samples], detail.history, policy)
    return found[Target(detail.row.id, sample_index)]
