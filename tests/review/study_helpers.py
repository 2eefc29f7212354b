"""Helpers of the study tests: a review with two words' candidates, and a scripted panel whose
answers make a confusion worked out by hand. A module of its own with a name unique in the suite
(as review_helpers is)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from review_helpers import make_result
from fapreview.core.review_terms import Target
from fapreview.review.store import Store
from fapreview.review.study.records import NONE_OF_THESE

D, S, N = "depressed", "suspicious", NONE_OF_THESE

#: The hand-worked panel: five reviewers, four items (1/1 and 1/2 meant as depressed, 2/1 and
#: 2/2 as suspicious). Per item, what each reviewer chooses and the similarity they give:
#:   1/1: D D D D N  -> 4/5 = 0.8      similarity 7 6 6 5 2 -> median 6
#:   1/2: D D D S S  -> 3/5 = 0.6      similarity 5 5 4 3 1 -> median 4
#:   2/1: S S S S S  -> 5/5 = 1.0      similarity 6 6 5 5 5 -> median 5
#:   2/2: S S D D N  -> 2/5 = 0.4      similarity 2 3 3 4 7 -> median 3
#: Fleiss' kappa by hand (n = 5 raters, N = 4 units): P_i = 0.6, 0.4, 1.0, 0.2, P-bar = 0.55;
#: column shares D 9/20, S 9/20, N 2/20, P_e = 0.415; kappa = 0.135 / 0.585 = 3/13.
#: Krippendorff's alpha (nominal) by hand: coincidences o_DD 5, o_SS 6, o_DS 2.5, o_DN 1.5, o_SN 0.5;
#: n_D 9, n_S 9, n_N 2; alpha = 1 - 19 * 9 / (400 - 166) = 63/234 = 7/26.
PANEL = ("ada", "ben", "cy", "dee", "eve")
LABELS = {"1/1": (D, D, D, D, N), "1/2": (D, D, D, S, S), "2/1": (S, S, S, S, S),
          "2/2": (S, S, D, D, N)}
SIMILARITY = {"1/1": (7, 6, 6, 5, 2), "1/2": (5, 5, 4, 3, 1), "2/1": (6, 6, 5, 5, 5),
              "2/2": (2, 3, 3, 4, 7)}
RATES = {"1/1": 0.8, "1/2": 0.6, "2/1": 1.0, "2/2": 0.4}
MEDIANS = {"1/1": 6.0, "1/2": 4.0, "2/1": 5.0, "2/2": 3.0}
KAPPA = 3 / 13
ALPHA = 7 / 26


def two_words(store: Store) -> None:
    """Candidate 1 (depressed, samples 1/1, 1/2) and candidate 2 (suspicious, 2/1, 2/2), by lena."""
    store.add_result(make_result("depressed", candidates=1, samples=2), "lena")
    store.add_result(make_result("suspicious", candidates=1, samples=2, pair=("anger", "disgust")),
                     "lena")


def numbers(store: Store, study_id: int) -> dict[str, int]:
    """Target text -> its trial number in the study."""
    return {str(t.target): t.number for t in store.studies.get(study_id).items}


def run_panel(answer: Callable[..., Any], by_target: dict[str, int], informed: bool = True) -> None:
    """Every reviewer of :data:`PANEL` gives the blind answers of :data:`LABELS` (intensity and
    confidence from the item and the reviewer), then the similarities, through ``answer(number,
    reviewer, **fields)``."""
    for r, who in enumerate(PANEL):
        for target, labels in LABELS.items():
            answer(by_target[target], who, label=labels[r], intensity=1 + (r + len(target)) % 5,
                   confidence=1 + r % 5, seconds=2.0 + r)
    if informed:
        for r, who in enumerate(PANEL):
            for target, ratings in SIMILARITY.items():
                answer(by_target[target], who, similarity=ratings[r], seconds=1.5)


def target(text: str) -> Target:
    return Target.parse(text)
