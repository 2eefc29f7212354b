"""The protocol of a recognition study, as perception experiments run one (PsychoPy, jsPsych): the
choice list, trial numbers that say nothing of what a trial shows, each reviewer's order drawn
from a recorded seed, the controls mixed in as catch trials, the checks of an answer, and what
comes next for a reviewer.

Pure functions over the study's records: the store calls them inside its transactions, and the
tests check them without a database.
"""

from __future__ import annotations

import hashlib
import math
import re
import unicodedata
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...core.lexicon import ARCHETYPES, Lexicon
from ...core.library import Library
from ...core.profile import centre_values
from ...core.review_terms import Target
from ...core.words import fold
from ..errors import StoreError
from .records import NEUTRAL, NONE_OF_THESE, RATINGS, Answer, Phase, Session, Study, Trial

#: Keys 1-9 and 0 pick a label in the study mode: no more choices than that.
MAX_CHOICES = 10
#: How many distractor words a study offers by default (fewer when the ten keys leave no room).
DISTRACTORS = 2
MAX_SEED = 2**63 - 1
_NAME = re.compile(r"^[^\x00-\x1f\x7f]{1,100}$")


class StudyError(StoreError):
    """A study, or an answer to one, that cannot be stored as asked; the message says why and
    nothing was stored."""


@dataclass(frozen=True)
class TrialSpec:
    """A trial before it is stored: an item (a stored target) or a control, what it is meant to
    be recognised as, the values shown and their provenance."""

    kind: str
    intended: str
    values: Mapping[int, int]
    source: Mapping[str, Any]
    target: Target | None = None
    sample_row: int | None = None


def check_study_name(name: str) -> str:
    clean = (name or "").strip()
    if not _NAME.match(clean):
        raise StudyError(f"a study's name must be 1-100 printable characters, not {name!r}")
    return clean


def check_seed(seed: object) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise StudyError(f"a study's seed is a whole number 0 to 2^63 - 1, not {seed!r}")
    return seed


def choice_list(words: Iterable[str], controls: bool,
                distractors: Iterable[str] = ()) -> tuple[str, ...]:
    """The study's words (its items' words, the distractors, and the six archetypes' when
    controls are mixed in), sorted, then "neutral" and "none of these": what a reviewer picks
    from, with keys 1-9 and 0. More than ten is refused: the study mode has ten keys, and a web
    bundle offers the same list. A word stored in several spellings (before words were kept in
    one form) is one choice, composed (NFC), in lower case when one of its spellings is."""
    fixed = (NEUTRAL, NONE_OF_THESE)
    spellings: dict[str, set[str]] = {}  # one choice per word, whatever its case or form
    for word in set(words) | set(distractors) | (set(ARCHETYPES) if controls else set()):
        if fold(word) not in {fold(f) for f in fixed}:
            spellings.setdefault(fold(word), set()).add(unicodedata.normalize("NFC", word).strip())
    chosen = [min(forms, key=lambda w: (w != w.lower(), w)) for forms in spellings.values()]
    choices = tuple(sorted(chosen)) + fixed
    if len(choices) > MAX_CHOICES:
        raise StudyError(f"a study offers at most {MAX_CHOICES} choices (keys 1-9 and 0); these "
                         f"items, distractors and controls would make {len(choices)}: "
                         f"{', '.join(choices)}")
    return choices


def default_distractors(lexicon: Lexicon, words: Iterable[str], controls: bool,
                        wanted: int = DISTRACTORS) -> tuple[str, ...]:
    """The lexicon's words nearest the items' words on the activation-evaluation wheel (Euclidean
    distance in the plane to the nearest item word, ties by name), other than the items' words and the archetypes: up to
    ``wanted`` of them, fewer when the ten keys leave no room. Near words are the plausible
    confusions, so a rater cannot find an intermediate word by elimination."""
    shown = set(words)
    room = MAX_CHOICES - len(choice_list(shown, controls))
    points = [(lexicon[w].activation, lexicon[w].evaluation) for w in sorted(shown) if w in lexicon]
    if not points or room <= 0:
        return ()

    def distance(term: str) -> tuple[float, str]:
        e = lexicon[term]
        # rounded: equal distances in decimal (0.728 and 0.728) must tie, whatever the floats say
        return round(min(math.hypot(e.activation - a, e.evaluation - v) for a, v in points), 9), term

    others = [t for t in lexicon if t not in shown and t not in ARCHETYPES
              and t not in (NEUTRAL, NONE_OF_THESE) and not lexicon[t].removed]
    return tuple(sorted(sorted(others, key=distance)[:min(wanted, room)]))


def check_distractors(words: Iterable[str], lexicon: Lexicon | None = None) -> tuple[str, ...]:
    """Distractors as given (``--distractors anxious,bored``): each a word (of the lexicon, when
    one is given), none twice."""
    out: list[str] = []
    for word in (" ".join(str(w).split()) for w in words):
        if not word or not _NAME.match(word):
            raise StudyError(f"a distractor is a word of 1-100 printable characters, not {word!r}")
        if lexicon is not None and word not in lexicon:
            raise StudyError(f"the distractor {word!r} is not a word of the lexicon")
        if word in out:
            raise StudyError(f"the distractor {word!r} is given twice")
        out.append(word)
    return tuple(out)


def control_specs(library: Library) -> list[TrialSpec]:
    """The catch trials: every profile of each of the six archetypes at its range centres, and
    the neutral face, which shows none of the study's words (its right answer: "neutral")."""
    specs = []
    for archetype in ARCHETYPES:
        for profile in library.profiles_of(archetype):
            values = centre_values(profile.faps)
            specs.append(TrialSpec("control", archetype, values, {
                "kind": "control", "profile": profile.name, "archetype": archetype,
                "values": "range centres", "library_digest": library.digest,
                "provenance": dict(profile.provenance)}))
    specs.append(TrialSpec("control", NEUTRAL, {}, {
        "kind": "control", "profile": NEUTRAL, "values": "none: the neutral face"}))
    return specs


def numbering(count: int, seed: int) -> list[int]:
    """Trial numbers 1..count in an order shuffled by the study's seed: trial i gets number
    ``numbering[i]``, so that neither items nor controls sit in a block of numbers."""
    rng = np.random.default_rng([seed, 0x57D1])
    return [int(n) + 1 for n in rng.permutation(count)]


def session_seed(study_seed: int, reviewer: str) -> int:
    """A reviewer's own seed, drawn from the study's seed and their name (recorded in their
    session): the same reviewer gets the same order again, each reviewer a different one."""
    digest = hashlib.sha256(f"{study_seed}\0{reviewer}".encode()).digest()
    return int.from_bytes(digest[:8], "big") >> 1


def draw_session(study: Study, reviewer: str, created: str) -> Session:
    """The reviewer's order: every trial once for the blind phase (controls mixed in), then every
    item once for the informed phase, each a permutation drawn from their seed."""
    seed = session_seed(study.seed, reviewer)
    rng = np.random.default_rng(seed)
    blind = tuple(int(n) for n in rng.permutation([t.number for t in study.trials]))
    informed = tuple(int(n) for n in rng.permutation([t.number for t in study.items]))
    return Session(reviewer, seed, blind, informed, created)


def next_step(study: Study, session: Session,
              current: Mapping[tuple[int, Phase], Answer]) -> tuple[Phase, Trial] | None:
    """What the reviewer sees next: the first trial of their blind order without a blind answer,
    then the first item of their informed order without a similarity; None when done."""
    for number in session.blind:
        if (number, "blind") not in current:
            return "blind", study.trial(number)
    for number in session.informed:
        if (number, "informed") not in current:
            return "informed", study.trial(number)
    return None


def current_answers(rows: Sequence[Answer]) -> dict[tuple[str, int, Phase], Answer]:
    """(reviewer, trial number, phase) -> the latest answer (a correction replaces what it
    corrects), from rows in id order."""
    return {(a.reviewer, a.number, a.phase): a for a in rows}


def check_rating(name: str, value: object) -> int:
    """A rating as stored, or a refusal that says its range."""
    lo, hi = RATINGS[name]
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise StudyError(f"{name} is a whole number {lo}-{hi}, not {value!r}")
    return value


def check_label(study: Study, label: str) -> str:
    """The choice ``label`` names (letter case and spaces aside), or a refusal that lists them."""
    wanted = fold(str(label))  # letter case, spaces and Unicode form aside
    for choice in study.choices:
        if fold(choice) == wanted:
            return choice
    raise StudyError(f"label {label!r} is not in study {study.id}'s choice list "
                     f"({', '.join(study.choices)})")


def check_seconds(seconds: float | None) -> float | None:
    if seconds is not None and not (0 <= seconds < float("inf")):
        raise StudyError(f"the time taken must be 0 seconds or more, not {seconds}")
    return seconds


def phase_of(label: str | None, intensity: int | None, confidence: int | None,
             similarity: int | None) -> tuple[bool, bool]:
    """Which phases an answer holds: (blind, informed). The blind one needs all three of label,
    intensity and confidence; the informed one a similarity."""
    blind_parts = [v is not None for v in (label, intensity, confidence)]
    if any(blind_parts) and not all(blind_parts):
        raise StudyError("a blind answer gives --label, --intensity and --confidence together")
    if not any(blind_parts) and similarity is None:
        raise StudyError("an answer gives --label, --intensity and --confidence (the blind phase), "
                         "or --similarity (the informed phase)")
    return all(blind_parts), similarity is not None
