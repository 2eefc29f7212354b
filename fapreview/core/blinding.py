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

from collections.abc import Hashable, Mapping

#: What a listing shows instead of a status it must not show yet.
HIDDEN = "hidden"

Key = tuple[Hashable, Hashable]


def revealed(mine: Mapping[Key, object | None]) -> frozenset[Key]:
    """The targets among ``mine`` (every target -> the reviewer's current verdict or None) whose
    status and other reviewers' verdicts the reviewer may see."""
    samples: dict[Hashable, list[tuple[Key, bool]]] = {}
    for key, verdict in mine.items():
        judged = samples.setdefault(key[0], [])
        if key[1] is not None:
            judged.append((key, verdict is not None))
    out: set[Key] = set()
    for candidate, judged in samples.items():
        own = mine.get((candidate, None)) is not None
        if own or (judged and all(done for _, done in judged)):
            out.add((candidate, None))
        out.update(k for k, done in judged if done or own)
    return frozenset(out)
