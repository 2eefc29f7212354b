"""What the app needs from the store and the render service, as plain types and protocols.

The model and the widgets are written against these, not against the store's or the face's
classes, so that the app is built and tested while those layers change, and so that the only
places that know their real APIs are :mod:`fapreview.app.adapters.store` and
:mod:`fapreview.app.adapters.render` (thin adapters, no logic).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Future
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, Literal, Protocol

from ...core.animation import Timing
from ...core.correction import Correction, FapChange
from ...core.errors import FapreviewError
from ...core.generate import Candidate, Result
from ...core.profile import Profile
from ...core.review_terms import Target, TargetStatus, Verdict, View
from ...core.rules import TraceEntry
from ...core.ruleset import RuleSet
from .drawn_faces import DrawnFace
from .study_ports import StudyPort

Mode = Literal["plain", "heatmap", "difference"]


@dataclass(frozen=True)
class SampleItem:
    """One Gaussian sample of a stored candidate: its index (what a :class:`Target` names), the
    seed it was drawn from and its values."""

    index: int
    seed: int
    values: Mapping[int, int]


@dataclass(frozen=True)
class CandidateItem:
    """One stored candidate as the review shows it: the store's id and its request's label around
    the core's own candidate (profile, trace, samples), as the store keeps it."""

    id: int
    request_label: str
    candidate: Candidate

    @property
    def key(self) -> str:
        return self.candidate.id

    @property
    def label(self) -> str:
        return f"{self.request_label} · {self.key}"

    @property
    def faps(self) -> Mapping[int, tuple[int, int]]:
        return self.candidate.faps

    @property
    def trace(self) -> Mapping[int, TraceEntry]:
        return self.candidate.trace

    @property
    def pair(self) -> tuple[str, ...]:
        """The archetypes it was merged from (the context shown beside it: the paper's Fig. 3,
        fear | depressed | sadness)."""
        return self.candidate.pair

    @property
    def parents(self) -> tuple[str, ...]:
        """The library profiles (by name) that made it, as its provenance records them."""
        return tuple(str(p) for p in self.candidate.profile.provenance.get("from") or ())

    @cached_property
    def samples(self) -> tuple[SampleItem, ...]:
        return tuple(SampleItem(i, s.seed, s.values) for i, s in enumerate(self.candidate.samples))

    def sample(self, index: int | None) -> SampleItem | None:
        """Its sample of that index (None: the candidate itself, or no such sample)."""
        samples = self.samples
        return samples[index] if index is not None and 0 <= index < len(samples) else None


@dataclass(frozen=True)
class SampleRef:
    """A sample as the candidate list shows it; its values come with the candidate's details."""

    index: int
    seed: int


@dataclass(frozen=True)
class CandidateSummary:
    """A candidate as the list needs it: what the store gives for 10,000 candidates at once,
    without profiles, traces and sample values (its :class:`CandidateItem`, asked for by id)."""

    id: int
    request_label: str
    key: str
    samples: tuple[SampleRef, ...] = ()

    @property
    def label(self) -> str:
        return f"{self.request_label} · {self.key}"


class StoreOffline(FapreviewError):
    """The store cannot be reached now (a server restarted, or out of reach). What was
    acknowledged is stored; a verdict or undo given meanwhile is kept and sent again with its
    UUID, so it is stored once."""


@dataclass(frozen=True)
class StatusDelta:
    """What changed in the store since a mark (the ``mark`` of the previous delta, opaque; None:
    everything): the statuses of every target of the candidates added or judged since, and the
    candidates added. ``everything``: replace what is held instead of updating it."""

    mark: Any
    statuses: Mapping[Target, TargetStatus]
    added: tuple[CandidateSummary, ...] = ()
    everything: bool = False


@dataclass(frozen=True)
class CommentItem:
    """A reviewer's comment as the app shows it: who, on what (``candidate`` or ``sample 2``),
    with which verdict, when."""

    reviewer: str
    on: str
    verdict: str | None
    text: str
    time: str
    #: what it is on, as the app's targets are keyed (None: not known)
    target: Target | None = None
    #: its verdict was undone since (the comment went back into its reviewer's draft)
    undone: bool = False

    def __str__(self) -> str:
        undone = ", undone" if self.undone else ""
        return f"{self.reviewer} ({self.verdict or 'undone'}{undone}, {self.on}): {self.text}"


@dataclass(frozen=True)
class CandidateNotes:
    """Why the candidate and each of its samples have their status (target -> the policy's
    reading, "approved: sample 2 approved by anna (majority)"), and every comment on them by
    every reviewer, oldest first."""

    reasons: Mapping[Target, str] = field(default_factory=dict)
    comments: tuple[CommentItem, ...] = ()


@dataclass(frozen=True)
class Undone:
    """An undone verdict: the target it was on and the comment it carried (put back into the
    comment field, so that undoing never loses what was typed)."""

    target: Target
    comment: str | None = None


@dataclass(frozen=True)
class StoredVerdict:
    """A verdict of the log as an undo would take it back (:meth:`StorePort.next_undo`): its id
    in the store and its UUID (the act that gave it, when it was given in a window), what and on
    what it was, its comment and when it was given (UTC, ISO 8601)."""

    id: int
    target: Target
    verdict: Verdict | None
    comment: str | None
    time: str
    uuid: str | None = None


class AlreadyStoredError(FapreviewError):
    """A request identical to one already stored; ``candidate_ids`` are the stored one's, so the
    window can offer to go there, and ``target`` (set by the controller) is its first sample."""

    def __init__(self, message: str, candidate_ids: Sequence[int]) -> None:
        super().__init__(message)
        self.candidate_ids = tuple(candidate_ids)
        self.target: Target | None = None


@dataclass(frozen=True)
class ExportSummary:
    """What an export writes (or would write), in words, and the names of its files: shown in
    the export dialog before and after (no files: nothing to export, and ``text`` says why)."""

    files: tuple[str, ...]
    text: str = ""


class EnginePort(Protocol):
    """The engines' formats over the open store (glTF, ARKit, FACS): the store's export with their
    files added, previewed and written as the store's export is."""

    @property
    def formats(self) -> Mapping[str, str]:
        """Format -> what it writes, as the dialog offers them."""

    def export_preview(self, policy: str, animated: bool, player: str, formats: Sequence[str],
                       each_sample: bool) -> ExportSummary: ...

    def export(self, out_dir: Path, policy: str, animated: bool, player: str, formats: Sequence[str],
               each_sample: bool) -> ExportSummary: ...


@dataclass(frozen=True)
class RenderKey:
    """Everything that changes a picture; frozen and hashable so it keys the cache.

    ``values`` are sorted (FAP, value) pairs; ``sample_id`` lets the store cache the PNG (None for
    the neutral face, which is the same for every sample); ``base`` (pairs too) is what mode
    ``difference`` compares ``values`` with (the generated face, the range centres)."""

    values: tuple[tuple[int, int], ...]
    view: View = "front"
    size: int = 512
    mode: Mode = "plain"
    sample_id: Target | None = None
    base: tuple[tuple[int, int], ...] = ()

    @classmethod
    def of(cls, values: Mapping[int, int], view: View, size: int, mode: Mode,
           sample_id: Target | None = None, base: Mapping[int, int] | None = None) -> RenderKey:
        def pairs(vals: Mapping[int, int]) -> tuple[tuple[int, int], ...]:
            return tuple(sorted((int(k), int(v)) for k, v in vals.items()))
        return cls(pairs(values), view, size, mode, sample_id, pairs(base or {}))

    @classmethod
    def neutral(cls, view: View, size: int) -> RenderKey:
        return cls((), view, size, "plain", None)


class PngCache(Protocol):
    """Where finished renders of samples are kept across sessions (the store's render cache), so a
    sample judged yesterday shows at once today."""

    def cached_png(self, key: RenderKey, head: str) -> bytes | None: ...

    def cache_png(self, key: RenderKey, head: str, png: bytes) -> None: ...


@dataclass(frozen=True)
class LineageStep:
    """One step of a candidate's lineage: the rules' candidate (``parent_id`` None, no reviewer)
    or a revision of its parent by a reviewer, when, why, and what it changed."""

    candidate_id: int
    parent_id: int | None = None
    reviewer: str | None = None
    time: str | None = None
    reason: str | None = None
    changes: tuple[FapChange, ...] = ()


class StorePort(PngCache, Protocol):
    """The review store as the app uses it; every call is synchronous, and quick on a file or a
    server in reach. A call that cannot reach a server raises :class:`StoreOffline`."""

    @property
    def path(self) -> Path | None:
        """The SQLite file (None on a server: see :attr:`location`)."""

    @property
    def location(self) -> str:
        """Where the review is, to show: a file's path or a server's URL (never a password)."""

    @property
    def role(self) -> str | None:
        """The server role the store connects as (None for a file): the reviewer by default."""

    def reviewers(self) -> list[str]: ...

    def ensure_reviewer(self, name: str) -> str:
        """Register ``name``; the name as stored (a stored reviewer's spelling when it differs
        only by case)."""

    def add_result(self, result: Result, reviewer: str) -> list[int]:
        """Store a generated result; the ids of its candidates, in order. An identical request
        stored already raises :class:`AlreadyStoredError` and stores nothing."""

    def candidates(self) -> list[CandidateSummary]:
        """Every candidate as the list shows it, in id order (no details: :meth:`candidate_items`)."""

    def candidate_items(self, ids: Sequence[int]) -> list[CandidateItem]:
        """The details of the candidates ``ids`` (profile, trace, sample values), in one call."""

    def changes(self, reviewer: str | None, mark: Any) -> StatusDelta:
        """What changed since ``mark`` (None: everything), for ``reviewer``'s "mine"."""

    def statuses(self, reviewer: str) -> dict[Target, TargetStatus]: ...

    def data_version(self) -> int:
        """Changes when another window or process has committed (not on this one's own writes)."""

    def ping(self) -> None:
        """Reach the store once (a tiny read); raises :class:`StoreOffline` while it cannot."""

    def record(self, reviewer: str, target: Target, verdict: Verdict, comment: str | None,
               seconds: float | None, uuid: str | None = None) -> None:
        """Stored (committed) when this returns. ``uuid``, made once per act and sent again
        with it after :class:`StoreOffline`, stores the verdict once."""

    def undo_last(self, reviewer: str, uuid: str | None = None) -> Undone | None:
        """Undo this reviewer's latest verdict: the target it was on and the comment it carried
        (None: nothing to undo). ``uuid`` as for :meth:`record`."""

    def next_undo(self, reviewer: str) -> StoredVerdict | None:
        """The verdict :meth:`undo_last` would undo now (None: nothing is left), so that the
        window can say which before it does."""

    def read_as(self, reviewer: str | None, lead: bool = False) -> None:
        """Read the review from now on as ``reviewer`` may see it (no peeking, held by the store:
        others' verdicts, comments and tallies only on what they have judged); ``lead``: the lead
        view, everything, recorded first (refused unless ``reviewer`` leads the review). None: as
        the store was opened (a server's role; a file: everything)."""

    def lead_refusal(self, reviewer: str) -> str | None:
        """Why ``reviewer`` may not have the lead view, in one line (None: they lead the review)."""

    def end_lead_view(self, reviewer: str) -> None:
        """Record that the lead ``reviewer`` turned the lead view off."""

    def candidate_notes(self, candidate_id: int, samples: Sequence[int] = ()) -> CandidateNotes:
        """What the review says about one candidate and its ``samples`` (their ids), from one read
        of its verdict log: why each has its status, and every comment on them."""

    def revise(self, reviewer: str, target: Target, correction: Correction, *,
               samples: int, seed: int | None, sigma_divisor: float) -> int:
        """Store a revision of the target's candidate (a new candidate linked to its parent, with
        fresh Gaussian samples of the corrected ranges; the edited on-screen sample kept as its
        first sample when values were edited); return the new candidate's id."""

    def lineage(self, candidate_id: int) -> list[LineageStep]:
        """The chain from the rules' candidate to this one: per step the candidate id, parent id,
        reviewer, time, reason and the FAP changes (core.correction.FapChange)."""

    def correct_archetype(self, reviewer: str, profile: Profile, correction: Correction) -> str:
        """Store a corrected profile of the archetype library (provenance "corrected by NAME
        from sadness-0: reason"); the new profile's name. The controller's library reloads."""

    def corrected_profiles(self) -> list[Profile]:
        """The library profiles corrected in this database, oldest first: what the app adds to
        the library it loaded (the request form's pairs, generate, the editor's list)."""

    def rule_sets(self) -> list[RuleSet]:
        """The rule sets this database keeps (the lead's fitted sets), oldest first: what the
        request form offers beside the default and literal rules."""

    def export_preview(self, policy: str, animated: bool,
                       player: str = "generic") -> ExportSummary: ...

    def export(self, out_dir: Path, policy: str, animated: bool,
               player: str = "generic") -> ExportSummary: ...

    def studies(self) -> StudyPort:
        """The recognition studies of this database (the study mode and the Results tab), as the
        window's reader may see them (:meth:`read_as`: an open study's results are interim and
        the lead's only)."""

    def close(self) -> None: ...


@dataclass(frozen=True)
class Rendered:
    """A finished render: ``image`` is whatever the view shows (a QImage in the app), ``png`` the
    encoded bytes for the store's cache when the service made them."""

    image: Any
    png: bytes | None = None
    #: what the head drew, FAP by FAP (None: not known, as for a picture from the PNG cache)
    drawn: DrawnFace | None = None


class RenderPort(Protocol):
    """The face's render service: one GL thread, futures back."""

    @property
    def head(self) -> str:
        """Names the head (model and digest) for the store's render cache."""

    def when_started(self, callback: Callable[[BaseException | None], None]) -> None:
        """Call ``callback`` once, from any thread, with None when the service is up or with the
        error that kept it from starting (at once when that is known already): the service starts
        in the background so that the window appears while the GL context and the head load."""

    def submit(self, key: RenderKey) -> Future[Rendered]: ...

    def from_png(self, png: bytes) -> Rendered:
        """Decode a cached PNG into what :meth:`submit` would have given."""

    def cannot_show(self) -> dict[int, str]:
        """FAP -> why the head cannot show it (empty until the service is up)."""

    def drawing(self, values: Mapping[int, int]) -> Future[DrawnFace]:
        """What the head draws for ``values``, FAP by FAP, found off the GUI thread (a render
        brings it along in :attr:`Rendered.drawn`; this is for faces shown from the PNG cache
        and for the warning before a request or a correction is stored)."""

    def save_clip(self, key: RenderKey, timing: Timing, out: str,
                  progress: Callable[[int, int], None] | None = None) -> Future[str]:
        """Render every frame of ``key``'s expression animated with ``timing`` (the animated
        `.fap` export's frames) and write an MP4, a GIF or a folder of PNG frames (by ``out``'s
        suffix), in the background; the future gives the path written. ``progress(done,
        total)`` hears of each distinct frame rendered, on the clip's own thread. A clip too
        large to hold or too long to render is refused (the future's error says how large)."""

    def close(self) -> None: ...


def sample_keys(items: Sequence[CandidateSummary | CandidateItem]) -> list[Target]:
    """Every judgeable target in order: each sample of each candidate, or the candidate itself
    when it has no samples."""
    out: list[Target] = []
    for c in items:
        if c.samples:
            out.extend(Target(c.id, s.index) for s in c.samples)
        else:
            out.append(Target(c.id))
    return out
