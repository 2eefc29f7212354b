"""The correction memory: when the panel has corrected and approved a profile for a word (or for
a point near a request's), generating that word again offers the approved profile as a candidate
too, beside the rules' own, so that the panel starts where it ended instead of correcting the
same thing again.

Pure: the store finds what the panel approved (:mod:`fapreview.review.memory`); this module
makes the offered candidates, marked as remembered (their provenance's ``kind``, their id's
``.memN`` and a note in every FAP's trace), with fresh samples drawn as the request's own are.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from types import MappingProxyType

from .generate import Candidate, Options, Result, with_samples
from .profile import Profile

#: A stored request whose point is this close (Whissell units) to the request's is the same
#: word: far less than the distance between any two words of the paper's Table 1 (0.58).
RADIUS = 0.25
#: The most remembered profiles one request is offered (the latest first).
MOST = 8
KIND = "remembered"


@dataclass(frozen=True)
class Remembered:
    """An approved corrected profile of the store: its candidate's row id, the request it was
    made for (``label``) and the candidate itself."""

    store_id: int
    label: str
    candidate: Candidate


def near(term: str | None, point: tuple[float, float], stored_term: str | None,
         stored: tuple[float | None, float | None]) -> bool:
    """Whether a stored request is the same word as, or a point near, the request's."""
    if term is not None and stored_term == term:
        return True
    a, e = stored
    if a is None or e is None:
        return False
    return math.hypot(a - point[0], e - point[1]) <= RADIUS


def offer(result: Result, remembered: Sequence[Remembered]) -> Result:
    """``result`` with each remembered profile (at most :data:`MOST`, the latest first, none
    whose ranges a candidate of the result already has) as a further candidate."""
    opts, token = result.request.options, result.request.label.token
    held = {tuple(c.faps.items()) for c in result.candidates}
    made: list[Candidate] = []
    for item in sorted(remembered, key=lambda r: -r.store_id):
        ranges = tuple(item.candidate.faps.items())
        if ranges in held or len(made) == MOST:
            continue
        held.add(ranges)
        made.append(_candidate(item, token, len(result.candidates) + len(made), opts))
    if not made:
        return result
    context = {**result.context, "remembered": [r.store_id for r in remembered
                                                if any(c.id.endswith(f".mem{r.store_id}")
                                                       for c in made)]}
    return replace(result, candidates=result.candidates + tuple(made),
                   context=MappingProxyType(context))


def _candidate(item: Remembered, token: str, m: int, opts: Options) -> Candidate:
    """The ``m``-th candidate of a request named ``token``: ``item``'s profile, marked."""
    old = item.candidate
    source = (f"the panel's corrected and approved profile {old.profile.name} (candidate "
              f"{item.store_id}, for {item.label}), offered again")
    profile = Profile.create(f"{token}-m{m}", old.faps, token, m, {
        "kind": KIND, "source": source, "from": list(old.profile.provenance.get("from", [])),
        "remembered": {"candidate": item.store_id, "key": old.id, "name": old.profile.name,
                       "request": item.label}})
    note = f"remembered: the panel approved this profile as candidate {item.store_id}"
    trace = {f: replace(e, notes=(*e.notes, note)) for f, e in old.trace.items()}
    fresh = Candidate(f"{old.id}.mem{item.store_id}", old.pair, old.profiles, profile,
                      MappingProxyType(trace))
    return with_samples(fresh, m, opts)
