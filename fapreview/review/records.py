"""What the review store hands out: the core's own typed objects (a :class:`Request`, a
:class:`Candidate` with its profile, trace and samples) wrapped with what only the store knows:
ids, who and when, tallies, statuses and the verdict history.

A candidate keeps one form from the core to a widget; JSON exists only in files and in the
store's columns (:mod:`fapreview.review.columns`).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, NamedTuple, get_args

from ..core.correction import FapChange
from ..core.generate import Candidate, Request, Sample
from ..core.profile import Profile
from .errors import UnknownTargetError
from .policy import Status, Tally

#: The largest row id either engine holds (a signed 64-bit integer).
MAX_ID = 2**63 - 1

Verdict = Literal["approve", "reject", "skip"]
VERDICTS: tuple[Verdict, ...] = get_args(Verdict)
Action = Literal["verdict", "undo"]


def check_id(value: int, what: str = "candidate") -> int:
    """``value`` as a row id (or sample index) the tables can hold: a whole number from 0 to
    :data:`MAX_ID`; a larger one names no row, and the engines would refuse it with a
    traceback, so it is refused here with one line (``what``: "candidate", "request")."""
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= MAX_ID:
        raise UnknownTargetError(
            f"there is no {what} {value}: ids are whole numbers from 0 to {MAX_ID} (2^63 - 1)")
    return value


class Target(NamedTuple):
    """What a verdict judges: candidate ``12`` as a whole, or one of its samples. A named tuple,
    so ``(12, 0)`` names the same target and a window can key its list by either.

    ``sample_index`` is the store's index, from 0 (the ``samples.idx`` column). A target has two
    textual forms, because people and files count differently and stored text must keep its
    meaning:

    * ``str(target)`` and :meth:`parse` are people's numbering, samples counted from 1 as the app,
      ``summary.csv`` and the export's file names count them: ``12/1`` is candidate 12's first
      sample. The command line, listings and messages use it.
    * :attr:`key` and :meth:`parse_key` are the machine form, the index itself: ``12/0`` is the
      first sample. It is what the store writes into its own JSON columns (a revision's
      ``edited_sample``, a study trial's ``target``) and what the export writes into
      ``profiles.json``, which were all written so before people's numbering reached the command
      line; rows stored then keep their meaning, and exports keep their bytes.
    """

    candidate_id: int
    sample_index: int | None = None

    @classmethod
    def parse(cls, text: str | int | tuple[int, int | None]) -> Target:
        """``"12"`` or ``12`` (a candidate), ``"12/1"`` (its first sample: text counts samples
        from 1) or ``(12, 0)`` (the same sample: a tuple or a Target holds the index)."""
        if isinstance(text, Target):
            return cls._checked(*text)
        if isinstance(text, tuple) and len(text) == 2:  # (candidate id, sample index or None)
            return cls._checked(int(text[0]), None if text[1] is None else int(text[1]))
        if isinstance(text, int) and not isinstance(text, bool):
            return cls._checked(text)
        candidate_id, number = cls._split(text, "write 12 for candidate 12, 12/1 for its first "
                                                "sample")
        if number == 0:
            raise UnknownTargetError(
                f"{str(text).strip()!r}: samples are counted from 1 ({candidate_id}/1 is "
                f"candidate {candidate_id}'s first sample)")
        if number is not None and number > MAX_ID + 1:
            check_id(candidate_id)
            raise UnknownTargetError(
                f"candidate {candidate_id} has no sample {number}: samples are counted from 1 "
                f"to {MAX_ID + 1} (2^63)")
        return cls._checked(candidate_id, None if number is None else number - 1)

    @classmethod
    def parse_key(cls, text: str) -> Target:
        """The target a stored :attr:`key` names (``"12/0"``: candidate 12's first sample)."""
        candidate_id, index = cls._split(text, "a stored target is 12 or 12/0 (the index)")
        return cls._checked(candidate_id, index)

    @staticmethod
    def _split(text: object, hint: str) -> tuple[int, int | None]:
        match = re.fullmatch(r"\s*c?(\d+)\s*(?:[/:]\s*s?(\d+)\s*)?", str(text))
        if not match:
            raise UnknownTargetError(f"{text!r} is not a candidate or sample id: {hint}")
        return int(match[1]), None if match[2] is None else int(match[2])

    @classmethod
    def _checked(cls, candidate_id: int, sample_index: int | None = None) -> Target:
        check_id(candidate_id)
        if sample_index is not None and not 0 <= sample_index <= MAX_ID:
            raise UnknownTargetError(
                f"candidate {candidate_id} has no sample index {sample_index}: sample indexes are "
                f"whole numbers from 0 to {MAX_ID} (2^63 - 1)")
        return cls(candidate_id, sample_index)

    @property
    def is_sample(self) -> bool:
        return self.sample_index is not None

    @property
    def key(self) -> str:
        """The machine form stored in JSON columns and exported files: ``12`` or ``12/0`` (the
        index), read back by :meth:`parse_key`."""
        return str(self.candidate_id) if self.sample_index is None else f"{self.candidate_id}/{self.sample_index}"

    @property
    def number(self) -> int | None:
        """The sample as people count it, from 1 (None for a candidate)."""
        return None if self.sample_index is None else self.sample_index + 1

    def __str__(self) -> str:
        """People's form: ``12`` or ``12/1`` (its first sample)."""
        return str(self.candidate_id) if self.sample_index is None else f"{self.candidate_id}/{self.number}"


#: What names a target in the store's API: a Target (or a ``(12, 0)`` tuple: the index), or
#: people's text ``"12/1"``, or a candidate's id (:meth:`Target.parse` reads each).
TargetLike = Target | str | int | tuple[int, int | None]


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


class TargetStatus(NamedTuple):
    """One reviewer's current verdict on a target (None: none yet) and the target's status."""

    mine: Verdict | None
    status: Status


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
