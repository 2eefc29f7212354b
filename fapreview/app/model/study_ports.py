"""What the study mode and the Results tab need from the store, as plain types and a protocol
(as :mod:`.ports` is for the review): the model and the widgets are written against these, and
only :mod:`fapreview.app.adapters.study_store` knows the store's study API."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal, Protocol

from ...core.animation import Timing

Phase = Literal["blind", "informed"]


@dataclass(frozen=True)
class StudyInfo:
    """A study as the study mode shows it: its choices (keys 1-9 and 0 pick them), a still or
    the clip."""

    id: int
    name: str
    choices: tuple[str, ...]
    #: "still" or "clip" (played with ``timing``)
    mode: str = "still"
    timing: Timing = field(default_factory=Timing)
    #: how many faces, and how many of them are items (the rest are controls)
    trials: int = 0
    items: int = 0


@dataclass(frozen=True)
class TrialView:
    """One face to judge: its number in the study, the phase, the values to render and, in the
    informed phase only, the word it was made to show."""

    number: int
    phase: Phase
    values: Mapping[int, int]
    intended: str | None = None


@dataclass(frozen=True)
class StudyState:
    """Where the reviewer stands: the next trial (None: done), the counts, and the blind trial
    answered last while a correction is still allowed (before the informed phase)."""

    info: StudyInfo
    next: TrialView | None
    blind_done: int
    blind_total: int
    informed_done: int
    informed_total: int
    last_blind: TrialView | None = None


@dataclass(frozen=True)
class StudyListItem:
    id: int
    name: str
    mode: str
    items: int
    controls: int
    answers: int


@dataclass(frozen=True)
class Coefficient:
    name: str
    value: float | None
    low: float | None
    high: float | None
    why_not: str = ""


@dataclass(frozen=True)
class ItemRate:
    number: int
    kind: str
    shows: str
    intended: str
    answers: int
    rate: float | None
    low: float | None
    high: float | None


@dataclass(frozen=True)
class StudyResults:
    """What the Results tab shows: the coefficients, per trial its recognition rate, the figures
    as PNG bytes (title, bytes), and how many answers it all rests on."""

    info: StudyInfo
    answers: int
    coefficients: tuple[Coefficient, ...]
    rates: tuple[ItemRate, ...]
    figures: tuple[tuple[str, bytes], ...]
    #: the study is open: the figures may still change (and only its lead sees them)
    interim: bool = False


class StudyPort(Protocol):
    """The store's studies as the app uses them; every call is quick and synchronous."""

    def studies(self) -> list[StudyListItem]: ...

    def start(self, study_id: int, reviewer: str) -> StudyState:
        """Start (or resume) the reviewer; their order is drawn and recorded on the first call."""

    def answer(self, study_id: int, number: int, reviewer: str, *, label: str | None = None,
               intensity: int | None = None, confidence: int | None = None,
               similarity: int | None = None, seconds: float | None = None,
               correct: bool = False, uuid: str | None = None) -> StudyState:
        """Store an answer (committed when this returns) and say where the reviewer stands."""

    def results(self, study_id: int) -> StudyResults:
        """The study's statistics and figures (a clear error when it has no answers)."""
