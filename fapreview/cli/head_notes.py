"""What the head will draw less than asked, said on the command line before a request or a
correction is stored (``generate``, ``review add``, ``review correct``, ``archetypes correct``).

The face's :func:`fapreview.face.drawn.drawing` says, without rendering, what the default head
draws for FAP values and why each reduction; these lines are that, for the values an expert will
judge: a candidate's samples (its range centres when it has none), a corrected profile's fresh
samples and edited sample, a corrected library profile's range centre and both ends (what
``fapreview mesh check`` measures the library at). They are warnings, on stderr: the request is
stored as asked, and the renders show the drawn values. The store never imports the face; the
command line does, here, and only when there is something to check (the face loads in a second
or two).
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Mapping
from typing import Any

from ..core.generate import Result, Sample
from ..core.profile import Profile

#: At most this many value sets are checked for one command (a drawing costs a few ms); a larger
#: request is checked on its first ones, and the note says so.
MAX_CHECKED = 400

ValueSets = Iterable[tuple[str, Mapping[int, int]]]


def short_lines(value_sets: ValueSets) -> list[str]:
    """One line per FAP drawn less than asked in any of ``value_sets`` (what, values): the set
    where it is drawn least, how many sets reduce it, and why."""
    from ..face.drawn import drawing  # the face only when something is checked

    worst: dict[int, tuple[float, str, Any]] = {}
    count: dict[int, int] = {}
    checked = 0
    sets = list(value_sets)
    for what, values in sets[:MAX_CHECKED]:
        checked += 1
        for d in drawing(values).short:
            count[d.fap] = count.get(d.fap, 0) + 1
            if d.fap not in worst or abs(d.share) < worst[d.fap][0]:
                worst[d.fap] = (abs(d.share), what, d)
    lines = []
    for fap in sorted(worst):
        _, what, d = worst[fap]
        times = f" (reduced in {count[fap]} of {checked})" if checked > 1 else ""
        lines.append(f"{what}: {d.describe()}{times}")
    if len(sets) > checked:
        lines.append(f"only the first {checked} of {len(sets)} sets of values were checked")
    return lines


def _samples(samples: Iterable[Sample], first: int = 1) -> list[tuple[str, Mapping[int, int]]]:
    return [(f"sample {k}", s.values) for k, s in enumerate(samples, first)]


def centre(profile: Profile) -> dict[int, int]:
    return {f: round((lo + hi) / 2) for f, (lo, hi) in profile.faps.items()}


def profile_sets(profile: Profile) -> list[tuple[str, Mapping[int, int]]]:
    """A profile's range centre and both ends, as the mesh check measures the library."""
    return [("its range centre", centre(profile)),
            ("its ranges' low ends", {f: lo for f, (lo, _) in profile.faps.items()}),
            ("its ranges' high ends", {f: hi for f, (_, hi) in profile.faps.items()})]


def warn(who: str, lines: list[str]) -> None:
    for line in lines:
        print(f"fapreview: warning: {who}, {line}", file=sys.stderr)


def warn_result(result: Result) -> None:
    """Each candidate's samples (or range centre) that the head must reduce."""
    budget = MAX_CHECKED
    for c in result.candidates:
        sets = _samples(c.samples) if c.samples else [("its range centre", centre(c.profile))]
        if budget <= 0:
            print(f"fapreview: warning: the head's drawing was checked for the first "
                  f"{MAX_CHECKED} sets of values only", file=sys.stderr)
            return
        warn(f"candidate {c.id}", short_lines(sets[:budget]))
        budget -= len(sets)


def warn_samples(who: str, samples: Iterable[Sample], edited: bool = False) -> None:
    """A revision's samples: the edited one first when ``edited``, then the fresh ones."""
    sets = _samples(samples)
    if edited and sets:
        sets[0] = ("the edited sample", sets[0][1])
        sets[1:] = [(f"fresh sample {k}", v) for k, (_, v) in enumerate(sets[1:], 1)]
    warn(who, short_lines(sets))


def warn_profile(who: str, profile: Profile) -> None:
    warn(who, short_lines(profile_sets(profile)))
