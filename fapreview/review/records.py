"""What the review store hands out: the core's own typed objects (a :class:`Request`, a
:class:`Candidate` with its profile, trace and samples) wrapped with what only the store knows:
ids, who and when, tallies, statuses and the verdict history.

A candidate keeps one form from the core to a widget; JSON exists only in files and in the
store's columns (:mod:`fapreview.review.columns`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, NamedTuple

from ..core.correction import FapChange
from ..core.generate import Candidate, Request, Sample
from ..core.profile import Profile
from ..core.review_terms import Status, Target, Verdict
from .policy import Tally

Action = Literal["verdict", "undo"]


@dataclass(frozen=True)
class RequestRow:
    """One stored generation request: the core's request, who asked and when, and what made its
    candidates: the point used (a word's comes from the lexicon, so ``request`` has none), the
    core's context (angles, t, r, w) and the digests of the lexicon and the library."""

    id: int
    created: str
    created_by: str
    request: Request
    activation: float | None
    evaluation: float | None
    context: Mapping[str, Any]
    lexicon_digest: str | None
    library_digest: str | None
    #: What of it is outside today's input bounds (stored by an earlier fapreview); empty for a
    #: request made today. Such a request reads, shows and exports as stored.
    notes: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        return self.request.label.text


class CandidateRow(NamedTuple):
    """A candidate as a list shows it: who it is and where its review stands under a policy.

    ``own_status`` is the policy over verdicts on the candidate itself; ``status`` also counts its
    samples (an undecided candidate with an approved sample is approved, see
    :func:`~fapreview.review.policy.candidate_status`), and is what export and ``--status`` use.
    A named tuple, not a dataclass: a list of 10,000 is built in a few milliseconds.
    """

    id: int
    request_id: int
    key: str
    label: str
    pair: tuple[str, ...]
    profiles: tuple[int, ...]
    n_samples: int
    tally: Tally
    own_status: Status
    approved_samples: int
    status: Status

    @property
    def target(self) -> Target:
        return Target(self.id)


@dataclass(frozen=True)
class SampleRow:
    """A core sample as stored: its row id and index, and its review; ``status`` is its own
    decision if any, else the candidate's."""

    id: int
    candidate_id: int
    index: int
    sample: Sample
    tally: Tally
    own_status: Status
    status: Status

    @property
    def target(self) -> Target:
        return Target(self.candidate_id, self.index)


@dataclass(frozen=True)
class VerdictRow:
    """One row of the append-only verdict log; ``verdict`` is the reviewer's verdict on the target
    after this act (None after undoing a first verdict); ``uuid`` is the id the client made for
    it (None on rows of schema 3 and earlier), which makes sending it again harmless."""

    id: int
    reviewer: str
    target: Target
    action: Action
    verdict: Verdict | None
    comment: str | None
    seconds: float | None
    created: str
    supersedes: int | None
    undoes: int | None
    uuid: str | None = None


@dataclass(frozen=True)
class CandidateDetail:
    """Everything about one candidate: the core's candidate (profile, trace per FAP, samples), its
    request, the review of it and of each sample, and the whole verdict history."""

    row: CandidateRow
    request: RequestRow
    candidate: Candidate
    samples: tuple[SampleRow, ...]
    history: tuple[VerdictRow, ...]
    #: What of the candidate or its samples is outside today's bounds (a range or value past the
    #: FAP's bound, stored by an earlier fapreview): readable, shown, never exported.
    notes: tuple[str, ...] = ()

    @property
    def current(self) -> tuple[VerdictRow, ...]:
        """Each reviewer's latest verdict on the candidate and on each sample (not undone to none)."""
        latest: dict[tuple[str, Target], VerdictRow] = {}
        for row in self.history:
            latest[(row.reviewer, row.target)] = row
        return tuple(sorted((r for r in latest.values() if r.verdict), key=lambda r: r.id))


@dataclass(frozen=True)
class LineageRow:
    """One step of a candidate's lineage, root first: the rules' candidate (``revision_id``,
    ``parent_id`` and ``reviewer`` None; ``created`` its request's time), or a revision of its
    parent: who, when, why, what it changed (the FAP diff), the correction as asked, the sample
    it was made on and how its samples were drawn."""

    candidate_id: int
    key: str
    created: str
    parent_id: int | None = None
    revision_id: int | None = None
    reviewer: str | None = None
    reason: str | None = None
    changes: tuple[FapChange, ...] = ()
    correction: Mapping[str, Any] = field(default_factory=dict)
    on_sample: Target | None = None
    seed: int | None = None
    sigma_divisor: float | None = None
    uuid: str | None = None

    @property
    def is_revision(self) -> bool:
        return self.revision_id is not None


@dataclass(frozen=True)
class ProfileRevisionRow:
    """A profile of the archetype library as an expert corrected it: the stored row (id, who,
    when, why, the diff, the profile it corrects by name) and the library profile it is
    (``profile``, named ``ROOT.rN``, its provenance saying all of that)."""

    id: int
    reviewer: str
    created: str
    parent_name: str
    reason: str
    changes: tuple[FapChange, ...]
    profile: Profile
    uuid: str

    @property
    def name(self) -> str:
        return self.profile.name


@dataclass(frozen=True)
class LeadViewRow:
    """A lead turning the lead view on (``shown``) or off: who, when, and the row's own id."""

    id: int
    reviewer: str
    shown: bool
    created: str
    uuid: str


@dataclass(frozen=True)
class CheckReport:
    """What ``fapreview db check`` prints."""

    location: str
    schema_version: int
    latest_version: int
    problems: tuple[str, ...]
    counts: Mapping[str, int] = field(default_factory=dict)
    #: What is odd but not wrong (kept as stored): reviewers whose names differ only by case.
    notes: tuple[str, ...] = ()
    #: Whether the engine found the database itself damaged (SQLite's integrity or foreign key
    #: check), rather than only the tallies out of step with the log.
    damaged: bool = False

    @property
    def ok(self) -> bool:
        return not self.problems and self.schema_version == self.latest_version
