"""No peeking: a reviewer sees other reviewers' verdicts on a face, and its review status, only
once they have given their own verdict on it. One expert's "approved" seen before judging is
an anchor, not a second opinion; a panel is worth its number only when each judges alone.

The rule, over targets as ``(candidate, None)`` (the candidate as a whole) and ``(candidate,
sample)``, each with the reviewer's current verdict (None: none, or undone to none):

* a sample is revealed once the reviewer has a verdict on it, or on its whole candidate;
* a candidate is revealed once the reviewer has a verdict on it, or on every one of its samples
  (its status sums up all of them, so one judged sample would show what the others got).

A skip is a verdict: it stays in the log, so judging after a skip shows there. Pure data, so that
the store's command line and the app's model (which may import only the core) apply one rule.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from typing import Any, Final

#: What a listing shows instead of a status it must not show yet.
HIDDEN: Final = "hidden"

Key = tuple[Hashable, Hashable]


def sample_revealed(on_sample: object | None, on_candidate: object | None) -> bool:
    """A sample: revealed once the reviewer has a verdict on it or on its whole candidate."""
    return on_sample is not None or on_candidate is not None


def candidate_revealed(on_candidate: object | None, on_samples: Iterable[object | None]) -> bool:
    """A candidate: revealed once the reviewer has a verdict on it, or on every one of its
    samples (none: only its own verdict reveals it)."""
    if on_candidate is not None:
        return True
    judged = [v is not None for v in on_samples]
    return bool(judged) and all(judged)


def revealed(mine: Mapping[tuple[Any, Any], object | None]) -> frozenset[Key]:
    """The targets among ``mine`` (every target -> the reviewer's current verdict or None) whose
    status and other reviewers' verdicts the reviewer may see."""
    samples: dict[Hashable, list[Key]] = {}
    for key in mine:
        keys = samples.setdefault(key[0], [])
        if key[1] is not None:
            keys.append(key)
    out: set[Key] = set()
    for candidate, keys in samples.items():
        own = mine.get((candidate, None))
        if candidate_revealed(own, (mine[k] for k in keys)):
            out.add((candidate, None))
        out.update(k for k in keys if sample_revealed(mine[k], own))
    return frozenset(out)
