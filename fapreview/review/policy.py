"""When is a candidate (or a sample) approved? The approval policy, kept apart from storage so the
app, the command line and the export all decide the same way, and a laboratory can pick its rule.

Every policy looks only at each reviewer's *latest* verdict on the target (history is kept, but a
change of mind replaces the earlier opinion) and counts approvals and rejections; a skip counts as
neither, like an abstention.
"""

from __future__ import annotations

import re
from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import NamedTuple

from ..core.review_terms import Status
from .errors import PolicyError


class Tally(NamedTuple):
    """Reviewers' current verdicts on one target, counted (a named tuple: cheap by the thousand)."""

    approvals: int = 0
    rejections: int = 0
    skips: int = 0

    @property
    def reviewers(self) -> int:
        return self.approvals + self.rejections + self.skips


class Policy(ABC):
    """Decides approval from a :class:`Tally`; :meth:`status` adds the other two states."""

    name: str

    @abstractmethod
    def approves(self, tally: Tally) -> bool:
        """True if the target counts as approved."""

    def status(self, tally: Tally) -> Status:
        """approved; else rejected once anyone rejects; else pending (no one has decided)."""
        if self.approves(tally):
            return "approved"
        if tally.rejections:
            return "rejected"
        return "pending"

    def __str__(self) -> str:
        return self.name

    def __repr__(self) -> str:
        return f"<policy {self.name}>"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Policy) and other.name == self.name

    def __hash__(self) -> int:
        return hash(self.name)


class Majority(Policy):
    """The default: at least one approval, and more approvals than rejections."""

    name = "majority"

    def approves(self, tally: Tally) -> bool:
        return tally.approvals >= 1 and tally.approvals > tally.rejections


class Unanimous(Policy):
    """At least one approval and no rejection at all (skips abstain)."""

    name = "unanimous"

    def approves(self, tally: Tally) -> bool:
        return tally.approvals >= 1 and tally.rejections == 0


class AtLeast(Policy):
    """At least ``k`` approvals, whatever the rejections (a panel that wants k yes-votes)."""

    def __init__(self, k: int) -> None:
        if k < 1:
            raise PolicyError(f"at-least-{k}: k must be 1 or more")
        self.k = k
        self.name = f"at-least-{k}"

    def approves(self, tally: Tally) -> bool:
        return tally.approvals >= self.k


DEFAULT_POLICY: Policy = Majority()
POLICY_HELP = ("majority (default: >=1 approval and more approvals than rejections), unanimous, "
               "at-least-K; a study's recognised>=R or similarity>=S, alone or joined with + "
               "(majority+recognised>=0.6)")

_AT_LEAST = re.compile(r"^(?:at-?least|min)[-:=]?(\d+)$")


def parse_verdict_policy(text: str) -> Policy:
    """``majority``, ``unanimous`` or ``at-least-K`` (also ``at-least:K``): a policy over the
    verdicts alone (:func:`fapreview.review.policies.parse_policy` reads a study's too)."""
    word = text.strip().lower()
    if word in ("majority", "default"):
        return Majority()
    if word in ("unanimous", "unanimity"):
        return Unanimous()
    match = _AT_LEAST.match(word)
    if match:
        return AtLeast(int(match[1]))
    raise PolicyError(f"unknown approval policy {text!r}; use {POLICY_HELP}")


class Decisions(dict[tuple[int, int, int], Status]):
    """Tally -> status under one policy, each distinct tally decided once: a listing of 10,000
    candidates holds only a few distinct tallies, and a dict lookup is what keeps it fast. A plain
    ``(approvals, rejections, skips)`` row of the database is a key as good as its :class:`Tally`
    (equal and of equal hash), so a listing need not build a Tally for every sample."""

    def __init__(self, policy: Policy) -> None:
        super().__init__()
        self.policy = policy

    def __missing__(self, counts: tuple[int, int, int]) -> Status:
        status = self[counts] = self.policy.status(Tally(*counts))
        return status


def candidate_status(own: Status, n_samples: int,
                     sample_statuses: Sequence[Status] | None) -> tuple[int, Status]:
    """How many of a candidate's samples count as approved, and the candidate's status.

    ``own`` is the policy over verdicts on the candidate itself, ``sample_statuses`` the samples'
    own decisions (None when no sample has a verdict). A sample's own decision wins; an undecided
    sample follows its candidate (:func:`effective_sample_status`), so an approved candidate counts
    all its samples but the rejected ones, and an undecided one only the approved ones, which then
    approve it (:func:`profile_status`).
    """
    if sample_statuses is None:
        approved = n_samples if own == "approved" else 0
    elif own == "approved":
        approved = n_samples - sample_statuses.count("rejected")
    else:
        approved = sample_statuses.count("approved")
    return approved, profile_status(own, approved)


def effective_sample_status(own: Status, candidate: Status) -> Status:
    """A sample's own decision wins (it is the more specific judgement, as in the paper's Fig. 3b
    approved and 3c rejected); an undecided sample follows its candidate."""
    return own if own != "pending" else candidate


def profile_status(own: Status, approved_samples: int) -> Status:
    """A candidate decided on its own keeps its decision; an undecided one counts as approved once
    any of its samples is, since an approved face approves the ranges that made it."""
    if own == "pending" and approved_samples:
        return "approved"
    return own
