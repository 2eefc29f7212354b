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
from pathlib import Path
from typing import Any, Literal, Protocol

from ...core.animation import Timing
from ...core.correction import Correction, FapChange
from ...core.generate import Result
from ...core.rules import TraceEntry
from .study_ports import StudyPort

Verdict = Literal["approve", "reject", "skip"]
View = Literal["front", "three-quarter"]
VIEWS: tuple[View, ...] = ("front", "three-quarter")
Mode = Literal["plain", "heatmap"]


@dataclass(frozen=True)
class SampleItem:
    """One Gaussian sample as the store holds it (``id`` is the store's id)."""

    id: Any
    index: int
    seed: int
    values: Mapping[int, int]


@dataclass(frozen=True)
class CandidateItem:
    """One stored candidate with what the review needs to show it."""

    id: Any
    request_label: str
    key: str
    faps: Mapping[int, tuple[int, int]]
    trace: Mapping[int, TraceEntry]
    samples: tuple[SampleItem, ...] = ()
    #: The archetypes it was merged from, and the library profiles (by name) that made it: the
    #: context shown beside it (the paper's Fig. 3: fear | depressed | sadness).
    pair: tuple[str, ...] = ()
    parents: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        return f"{self.request_label} · {self.key}"


Target = tuple[Any, Any]  # (candidate id, sample id or None for the candidate itself)


@dataclass(frozen=True)
class TargetStatus:
    """``mine``: this reviewer's latest verdict (None: none); ``status``: approved / rejected /
    pending under the store's approval policy, over every reviewer."""

    mine: Verdict | None = None
    status: str = "pending"


@dataclass(frozen=True)
class ExportSummary:
    """What an export writes (or would write), in words, and the names of its files: shown in
    the export dialog before and after (no files: nothing to export, and ``text`` says why)."""

    files: tuple[str, ...]
    text: str = ""


@dataclass(frozen=True)
class RenderKey:
    """Everything that changes a picture; frozen and hashable so it keys the cache.

    ``values`` are sorted (FAP, value) pairs; ``sample_id`` lets the store cache the PNG (None for
    the neutral face, which is the same for every sample)."""

    values: tuple[tuple[int, int], ...]
    view: View = "front"
    size: int = 512
    mode: Mode = "plain"
    sample_id: Any = field(default=None, compare=True)

    @classmethod
    def of(cls, values: Mapping[int, int], view: View, size: int, mode: Mode,
           sample_id: Any = None) -> RenderKey:
        return cls(tuple(sorted((int(k), int(v)) for k, v in values.items())), view, size, mode,
                   sample_id)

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

    candidate_id: Any
    parent_id: Any = None
    reviewer: str | None = None
    time: str | None = None
    reason: str | None = None
    changes: tuple[FapChange, ...] = ()


class StorePort(PngCache, Protocol):
    """The review store as the app uses it; every call is quick and synchronous (SQLite)."""

    @property
    def path(self) -> Path: ...

    def reviewers(self) -> list[str]: ...

    def ensure_reviewer(self, name: str) -> None: ...

    def add_result(self, result: Result, reviewer: str) -> list[Any]:
        """Store a generated result; the ids of its candidates, in order."""

    def candidates(self) -> list[CandidateItem]: ...

    def statuses(self, reviewer: str) -> dict[Target, TargetStatus]: ...

    def data_version(self) -> int:
        """Changes when another window or process has committed (not on this one's own writes)."""

    def record(self, reviewer: str, target: Target, verdict: Verdict, comment: str | None,
               seconds: float | None) -> None:
        """Stored (committed) when this returns."""

    def undo(self, reviewer: str) -> Target | None:
        """Undo this reviewer's latest verdict; the target it was on (None: nothing to undo)."""

    def revise(self, reviewer: str, target: Target, correction: Correction, *,
               samples: int, seed: int | None, sigma_divisor: float) -> Any:
        """Store a revision of the target's candidate (a new candidate linked to its parent, with
        fresh Gaussian samples of the corrected ranges; the edited on-screen sample kept as its
        first sample when values were edited); return the new candidate's id."""

    def lineage(self, candidate_id: Any) -> list[LineageStep]:
        """The chain from the rules' candidate to this one: per step the candidate id, parent id,
        reviewer, time, reason and the FAP changes (core.correction.FapChange)."""

    def correct_archetype(self, reviewer: str, profile_name: str,
                          correction: Correction) -> str:
        """Store a corrected profile of the archetype library (provenance "corrected by NAME
        from sadness-0: reason"); the new profile's name. The controller's library reloads."""

    def export_preview(self, policy: str, animated: bool) -> ExportSummary: ...

    def export(self, out_dir: Path, policy: str, animated: bool) -> ExportSummary: ...

    def studies(self) -> StudyPort:
        """The recognition studies of this database (the study mode and the Results tab)."""

    def close(self) -> None: ...


@dataclass(frozen=True)
class Rendered:
    """A finished render: ``image`` is whatever the view shows (a QImage in the app), ``png`` the
    encoded bytes for the store's cache when the service made them."""

    image: Any
    png: bytes | None = None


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

    def save_clip(self, key: RenderKey, timing: Timing, out: str) -> Future[str]:
        """Render every frame of ``key``'s expression animated with ``timing`` (the animated
        `.fap` export's frames) and write an MP4, a GIF or a folder of PNG frames (by ``out``'s
        suffix), in the background; the future gives the path written."""

    def close(self) -> None: ...


def sample_keys(items: Sequence[CandidateItem]) -> list[Target]:
    """Every judgeable target in order: each sample of each candidate, or the candidate itself
    when it has no samples."""
    out: list[Target] = []
    for c in items:
        if c.samples:
            out.extend((c.id, s.id) for s in c.samples)
        else:
            out.append((c.id, None))
    return out
