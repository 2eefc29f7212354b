"""What the store hands out about recognition studies: the study with its protocol and trials, a
reviewer's session (their recorded trial order), answers, and where a reviewer stands.

Plain frozen objects, as :mod:`fapreview.review.records` has for the review: the command line,
the report and the app's adapter read these and never a row.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from ...core.animation import Timing
from ...core.review_terms import Target
from ..errors import StoreError

Phase = Literal["blind", "informed"]
PHASES: tuple[Phase, ...] = ("blind", "informed")
Kind = Literal["item", "control"]
Mode = Literal["still", "clip"]
OwnItems = Literal["warn", "refuse"]
#: The last choice of every study: what a face that shows none of the words gets.
NONE_OF_THESE = "none of these"
#: The neutral control's name, and the choice before "none of these" that is its right answer
#: (studies made before the choice existed keep "none of these" as that answer).
NEUTRAL = "neutral"
#: Who answered: the lab panel (reviewers, in the app or the CLI) or online raters (pseudonymous
#: participants of the study's web bundle, imported by the lead).
Group = Literal["lab", "online"]
GROUPS: tuple[Group, ...] = ("lab", "online")
#: Ratings and their ranges: intensity and confidence in the blind phase, similarity in the
#: informed one (the paper's 1-7).
RATINGS: Mapping[str, tuple[int, int]] = {"intensity": (1, 5), "confidence": (1, 5),
                                          "similarity": (1, 7)}


@dataclass(frozen=True)
class Settings:
    """A study's protocol: a still render or the animated clip (with its timing), the choice list
    (the study's words, then "none of these"), whether controls are mixed in, and the digest of the
    library the controls were taken from."""

    mode: Mode = "still"
    choices: tuple[str, ...] = ()
    controls: bool = False
    timing: Timing = field(default_factory=Timing)
    library_digest: str | None = None
    #: words of the lexicon offered besides the items' (so that no choice is found by
    #: elimination); empty in studies made before distractors existed
    distractors: tuple[str, ...] = ()
    #: "warn" or "refuse" when an item's creator or approver is (or joins) the panel
    own_items: OwnItems = "warn"

    def as_dict(self) -> dict[str, Any]:
        t = self.timing
        out: dict[str, Any] = {
            "mode": self.mode, "choices": list(self.choices), "controls": self.controls,
            "timing": {"fps": t.fps, "onset": t.onset, "apex": t.apex, "offset": t.offset},
            "library_digest": self.library_digest}
        if self.distractors or self.own_items != "warn":  # older studies' settings stay as they were
            out.update(distractors=list(self.distractors), own_items=self.own_items)
        return out

    @classmethod
    def from_dict(cls, raw: Mapping[str, Any]) -> Settings:
        t = raw.get("timing") or {}
        return cls(raw.get("mode", "still"), tuple(raw.get("choices", ())),
                   bool(raw.get("controls")), Timing(int(t.get("fps", 25)), float(t.get("onset", 0.5)),
                                                     float(t.get("apex", 1.0)), float(t.get("offset", 0.5))),
                   raw.get("library_digest"), tuple(raw.get("distractors", ())),
                   "refuse" if raw.get("own_items") == "refuse" else "warn")


@dataclass(frozen=True)
class Trial:
    """One face of a study: its number in the study (shuffled by the seed, so it tells nothing),
    whether it is an item or a control, the stored target an item shows, the word it is meant to
    be recognised as, the FAP values shown and where they came from. Until the reader's blind
    phase is over, the target and the source read empty and the word as None (hidden)."""

    id: int
    number: int
    kind: Kind
    target: Target | None
    intended: str | None
    values: Mapping[int, int]
    source: Mapping[str, Any]

    @property
    def is_item(self) -> bool:
        return self.kind == "item"

    @property
    def word(self) -> str:
        """The intended word, for a reader who may see it (the report's, the lead's); hidden (a
        reviewer's blind phase) it is refused rather than read as no word."""
        if self.intended is None:
            raise StoreError(f"the intended word of trial {self.number} is hidden until your blind "
                             "phase of its study is over")
        return self.intended


@dataclass(frozen=True)
class Study:
    """A stored study: its protocol, its trials in number order and its panel (empty: open to
    every reviewer)."""

    id: int
    name: str
    created: str
    created_by: str
    #: the numbering's and every reviewer's order's seed
    seed: int
    #: names; empty: open to every reviewer
    panel: tuple[str, ...]
    settings: Settings
    trials: tuple[Trial, ...]
    #: when and by whom the study was closed (None: open, its report interim)
    closed: Closure | None = None

    @property
    def items(self) -> tuple[Trial, ...]:
        return tuple(t for t in self.trials if t.is_item)

    @property
    def controls(self) -> tuple[Trial, ...]:
        return tuple(t for t in self.trials if not t.is_item)

    @property
    def choices(self) -> tuple[str, ...]:
        return self.settings.choices

    def trial(self, number: int) -> Trial:
        for t in self.trials:
            if t.number == number:
                return t
        raise KeyError(number)

    def admits(self, reviewer: str) -> bool:
        return not self.panel or reviewer in self.panel


@dataclass(frozen=True)
class Closure:
    """A study's closing: from then on its answers are final and its report is final."""

    closed: str
    closed_by: str


@dataclass(frozen=True)
class Session:
    """A reviewer's recorded order: the seed drawn from the study's seed and their name, every
    trial once for the blind phase, every item once for the informed phase (trial numbers)."""

    reviewer: str
    seed: int
    blind: tuple[int, ...]
    informed: tuple[int, ...]
    created: str


@dataclass(frozen=True)
class Answer:
    """One row of the append-only answer log. ``supersedes`` names the answer it corrects."""

    id: int
    study_id: int
    number: int
    reviewer: str
    phase: Phase
    label: str | None
    intensity: int | None
    confidence: int | None
    similarity: int | None
    seconds: float | None
    created: str
    supersedes: int | None
    uuid: str | None


@dataclass(frozen=True)
class Progress:
    """Where one reviewer stands in a study: their session (None before they start), their current
    answers by (trial number, phase), and what comes next (None when they are done)."""

    study: Study
    reviewer: str
    session: Session | None
    current: Mapping[tuple[int, Phase], Answer]
    next: tuple[Phase, Trial] | None

    def done(self, phase: Phase) -> int:
        return sum(1 for (_, p) in self.current if p == phase)

    def total(self, phase: Phase) -> int:
        return len(self.study.trials) if phase == "blind" else len(self.study.items)

    @property
    def finished(self) -> bool:
        return self.next is None

    @property
    def phase(self) -> Phase | None:
        return None if self.next is None else self.next[0]


@dataclass(frozen=True)
class StudyRow:
    """A study as ``study list`` shows it."""

    id: int
    name: str
    created: str
    mode: Mode
    items: int
    controls: int
    panel: tuple[str, ...]
    answers: int
    reviewers: int


@dataclass(frozen=True)
class Figures:
    """A study's figures for one stored target, for approval policies and the export's provenance:
    the share of the panel who recognised it (chose the intended word in the blind phase), the
    median similarity (informed phase), and how many answers each rests on."""

    study_id: int
    study: str
    number: int
    intended: str
    recognised: float | None
    blind_answers: int
    similarity: float | None
    informed_answers: int
    group: Group = "lab"

    def as_dict(self) -> dict[str, Any]:
        return {"study_id": self.study_id, "study": self.study, "item": self.number,
                "intended": self.intended,
                "recognition_rate": None if self.recognised is None else round(self.recognised, 6),
                "blind_answers": self.blind_answers, "similarity_median": self.similarity,
                "informed_answers": self.informed_answers}


@dataclass(frozen=True)
class OnlineRun:
    """One imported run of the study's web bundle: a pseudonymous participant (an id the page drew,
    never a name), the run's id, the participant's seed and orders, whether the attention check
    was passed (a failed run is kept apart: never counted), and where it came from."""

    id: int
    participant: str
    run: str
    bundle: str
    seed: int
    blind: tuple[int, ...]
    informed: tuple[int, ...]
    attention: Literal["passed", "failed"]
    source: str
    imported: str
    imported_by: str

    @property
    def counted(self) -> bool:
        return self.attention == "passed"


@dataclass(frozen=True)
class OwnItem:
    """A panel member who made or approved one of the study's items (so does not judge it blind)."""

    name: str
    item: str
    how: str  # "created" or "approved"


@dataclass(frozen=True)
class ReportData:
    """What a study's report reads, in one snapshot: the study, the lab panel's answer log and
    sessions, and the imported online runs with their answers (whose reviewer is the run's
    participant; the failed runs' too, kept apart by the report)."""

    study: Study
    log: tuple[Answer, ...] | list[Answer]
    sessions: Mapping[str, Session]
    runs: tuple[OnlineRun, ...] = ()
    online: tuple[Answer, ...] = ()

    def online_log(self, counted: bool = True) -> list[Answer]:
        """The online answers of the runs that passed the attention check (``counted``), or of
        those that failed it."""
        keep = {r.participant for r in self.runs if r.counted == counted}
        return [a for a in self.online if a.reviewer in keep]
