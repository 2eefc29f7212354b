"""Helpers of the rule-set tests: a simulated panel that corrects every candidate of a dozen
requests to what a hidden rule set makes (plus noise), approves its corrections, and the
comparison of candidates with what it approved. A module of its own (not conftest) with a name
unique in the suite."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from fapreview.core.correction import Correction
from fapreview.core.faps import UNIDIRECTIONAL
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import Lexicon
from fapreview.core.library import Library
from fapreview.core.profile import Range
from fapreview.core.ruleset import Params, RuleSet
from fapreview.core.values import BOUNDS
from fapreview.review.store import Store

#: The panel's own rules: every parameter away from fapreview's default.
HIDDEN = RuleSet("hidden", Params(weight_start=0.15, weight_end=0.7, activation_shift=6.0,
                                  length_factor=0.6, rule4_factor=0.35, category_power=1.6),
                 provenance={"source": "the simulated panel of tests/review/rules_helpers.py"})
#: A dozen words: the paper's three pairs, fear's two words of its own category, and seven
#: points between other pairs of archetypes.
WORDS: tuple[tuple[str | None, float | None, float | None], ...] = (
    ("depressed", None, None), ("suspicious", None, None), ("guilty", None, None),
    ("terrified", None, None), ("worried", None, None),
    (None, 1.0, -2.6), (None, -1.5, -2.0), (None, 2.0, -0.5), (None, 2.5, 1.0),
    (None, 1.5, 2.5), (None, -1.0, 2.0), (None, -2.0, -0.5))
NOISE = 3.0


def request(word: tuple[str | None, float | None, float | None], rules: RuleSet | None = None,
            samples: int = 0) -> Request:
    term, a, e = word
    return Request(term, a, e, options=Options(samples=samples, rules=rules))


def noisy(faps: Mapping[int, Range], rng: np.random.Generator) -> dict[int, Range]:
    """``faps`` with Gaussian noise on every bound, kept a valid range of each FAP."""
    out = {}
    for fap, (lo, hi) in faps.items():
        bound = BOUNDS[fap]
        a, b = sorted(int(np.clip(round(x + rng.normal(0.0, NOISE)), -bound, bound))
                      for x in (lo, hi))
        if fap in UNIDIRECTIONAL:
            a, b = max(a, 0), max(b, 0)
        out[fap] = (a, b)
    return out


def simulate_panel(target: str | Path, lexicon: Lexicon, library: Library,
                   words: Sequence[tuple[str | None, float | None, float | None]] = WORDS,
                   seed: int = 7) -> dict[int, dict[int, Range]]:
    """Store each word's candidates under the default rules, correct each to the hidden rules'
    ranges plus noise, and have two reviewers approve the corrections; the approved ranges by
    revision candidate id."""
    rng = np.random.default_rng(seed)
    approved: dict[int, dict[int, Range]] = {}
    with Store.open(target) as store:
        for word in words:
            made = generate(request(word), lexicon, library)
            panel = {c.id: c for c in generate(request(word, HIDDEN), lexicon, library).candidates}
            request_id = store.add_result(made, "anna")
            for row, cand in zip(store.candidates(request_id=request_id), made.candidates,
                                 strict=True):
                wanted = noisy(panel[cand.id].faps, rng)
                correction = Correction("the panel's own rules", ranges=wanted,
                                        drop=frozenset(set(cand.faps) - set(wanted)))
                revised = store.add_revision("anna", row.id, correction, samples=0, seed=1)
                for who in ("anna", "bob"):
                    store.record_verdict(who, revised.id, "approve")
                approved[revised.id] = wanted
    return approved


def bound_difference(ours: Mapping[int, Range], theirs: Mapping[int, Range]) -> tuple[float, int]:
    """The summed absolute bound difference over both profiles' FAPs (a FAP one lacks is the
    neutral face there, (0, 0)), and how many bounds."""
    total = 0.0
    faps = set(ours) | set(theirs)
    for fap in faps:
        a, b = ours.get(fap, (0, 0)), theirs.get(fap, (0, 0))
        total += abs(a[0] - b[0]) + abs(a[1] - b[1])
    return total, 2 * len(faps)
