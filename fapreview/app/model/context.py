"""What is shown beside a candidate for judging it (the paper's Fig. 3: fear | depressed |
sadness): the neutral face and the two library profiles it was merged from, at their range
centres, in the review's view. Qt-free: the review asks for these render keys and the widgets
only place them."""

from __future__ import annotations

from dataclasses import dataclass

from ...core.library import Library
from ...core.profile import Profile, centre_values
from ...core.review_terms import View
from .ports import CandidateItem, RenderKey

#: Render size of a context face (they are shown smaller than the candidate).
CONTEXT_SIZE = 256


@dataclass(frozen=True)
class ContextFace:
    """One face beside the candidate: its caption and render key (None: nothing to render, and
    the caption says why)."""

    caption: str
    key: RenderKey | None


def find_profile(library: Library, name: str) -> Profile | None:
    return next((p for p in library.all_profiles() if p.name == name), None)


def parent_profiles(candidate: CandidateItem, library: Library) -> list[tuple[str, Profile | None]]:
    """The library profiles that made the candidate, by name (None: not in this library), in
    the order of its pair."""
    names = list(candidate.parents)
    if not names:  # an older store without provenance: the pair's profiles by index from the key
        names = [f"{a}-0" for a in candidate.pair]
    return [(n, find_profile(library, n)) for n in names]


def context_faces(candidate: CandidateItem | None, library: Library, view: View,
                  size: int = CONTEXT_SIZE) -> list[ContextFace]:
    """Neutral, then each parent at its range centres; a candidate of one archetype's own
    category has one parent."""
    faces = [ContextFace("neutral", RenderKey.neutral(view, size))]
    if candidate is None:
        return faces
    for name, profile in parent_profiles(candidate, library):
        if profile is None:
            faces.append(ContextFace(f"{name} (not in this library)", None))
        else:
            faces.append(ContextFace(f"{name} (centres)",
                                     RenderKey.of(centre_values(profile.faps), view, size, "plain")))
    return faces
