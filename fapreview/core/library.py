"""The archetype profile library: every archetype's profiles P^(0), P^(1), ... with provenance.

Only fear P^(0) and sadness P^(0) are published (the paper's Table 2); the others are authored by
fapreview from public facts (see :mod:`fapreview.core.authoring`) and say so. A laboratory that holds
better tables loads its own file with ``--library FILE``; an exported set of approved profiles loads
the same way, so an approved intermediate can itself be combined (the paper's future work).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

from .datafile import canonical_sha256, parse_json, read_text
from .errors import FapreviewError, LibraryError, brief
from .numbers import whole_number
from .profile import Profile, ranges_to_dict

FORMAT = "fapreview-library"
PACKAGED = "fapreview/core/data/archetypes.json"
#: The provenance kind of a profile of the library corrected by an expert
#: (:func:`fapreview.core.revision.corrected_profile`): an emotion of its own, which takes the
#: place on the wheel of the archetype it corrects (its provenance's ``archetype``).
CORRECTED = "corrected"


def wheel_archetype(profile: Profile) -> str:
    """The emotion whose place on the wheel ``profile`` takes: the archetype a corrected profile
    corrects, else its own archetype."""
    prov = profile.provenance
    if prov.get("kind") == CORRECTED and isinstance(prov.get("archetype"), str):
        return str(prov["archetype"])
    return str(profile.archetype or profile.name)


def profile_to_dict(profile: Profile) -> dict[str, Any]:
    return {
        "id": profile.name,
        "archetype": profile.archetype,
        "index": profile.index,
        "faps": ranges_to_dict(profile.faps),
        "provenance": dict(profile.provenance),
    }


def profile_from_dict(raw: Any, origin: str) -> Profile:
    if not isinstance(raw, dict):
        raise LibraryError(f"{origin}: every profile is a JSON object, got {brief(raw)}")
    name = raw.get("id")
    if not isinstance(name, str) or not name.strip():
        raise LibraryError(f"{origin}: a profile has no 'id' (a name)")
    archetype = raw.get("archetype")
    if not isinstance(archetype, str) or not archetype:
        raise LibraryError(f"{origin}: profile {brief(name)} names no 'archetype'")
    index = raw.get("index")
    number = whole_number(index)
    if number is None or number < 0:
        raise LibraryError(f"{origin}: profile {brief(name)} needs an 'index' (0, 1, ...)")
    faps = raw.get("faps")
    if not isinstance(faps, dict) or not faps:
        raise LibraryError(f"{origin}: profile {brief(name)} has no 'faps'")
    provenance = raw.get("provenance")
    if not isinstance(provenance, dict) or not isinstance(provenance.get("source"), str) \
            or not provenance["source"].strip():
        raise LibraryError(f"{origin}: profile {brief(name)} must record its provenance ('source', "
                           "a text that says where its numbers came from)")
    try:
        return Profile.create(name, faps, archetype, index, provenance)
    except FapreviewError as err:
        raise LibraryError(f"{origin}: {err}") from None


class Library(Mapping[str, tuple[Profile, ...]]):
    """Archetype (or any emotion an exported set holds) -> its profiles, ordered by index."""

    def __init__(self, profiles: Sequence[Profile], origin: str = "<library>") -> None:
        grouped: dict[str, list[Profile]] = {}
        names: set[str] = set()
        for profile in profiles:
            if profile.name in names:
                raise LibraryError(f"{origin}: two profiles are called {brief(profile.name)}")
            names.add(profile.name)
            grouped.setdefault(str(profile.archetype), []).append(profile)
        ordered: dict[str, tuple[Profile, ...]] = {}
        for archetype, group in grouped.items():
            group.sort(key=lambda p: p.index or 0)
            indices = [p.index for p in group]
            if indices != list(range(len(group))):
                raise LibraryError(
                    f"{origin}: the profiles of {brief(archetype)} must be numbered 0, 1, ... "
                    f"without gaps, got {indices}"
                )
            ordered[archetype] = tuple(group)
        self._profiles = MappingProxyType(ordered)
        self.origin = origin

    def __getitem__(self, archetype: str) -> tuple[Profile, ...]:
        return self._profiles[archetype]

    def __iter__(self) -> Iterator[str]:
        return iter(self._profiles)

    def __len__(self) -> int:
        return len(self._profiles)

    def profiles_of(self, archetype: str) -> tuple[Profile, ...]:
        try:
            return self._profiles[archetype]
        except KeyError:
            raise LibraryError(
                f"the library ({self.origin}) has no profile of {brief(archetype)}; "
                f"it holds {', '.join(sorted(self._profiles)) or 'nothing'}"
            ) from None

    def wheel_emotion(self, emotion: str) -> str:
        """Where ``emotion`` sits on the wheel, by name: itself, or for a corrected profile of
        the library (``sadness-0.r3``) the archetype it corrects, so that it can be one of a
        pair although the lexicon has no word for it."""
        profiles = self._profiles.get(emotion)
        return wheel_archetype(profiles[0]) if profiles else emotion

    def all_profiles(self) -> list[Profile]:
        return [p for group in self._profiles.values() for p in group]

    def to_dict(self) -> dict[str, Any]:
        return {"format": FORMAT, "version": 1,
                "profiles": [profile_to_dict(p) for p in self.all_profiles()]}

    @property
    def digest(self) -> str:
        """sha256 of the profiles in canonical form, recorded with every request."""
        return canonical_sha256(self.to_dict()["profiles"])


def parse_library(text: str, origin: str) -> Library:
    data = parse_json(text, origin, FORMAT, "profile library", LibraryError)
    profiles = data.get("profiles")
    if not isinstance(profiles, list) or not profiles:
        raise LibraryError(f"{origin}: 'profiles' must be a non-empty list")
    return Library([profile_from_dict(raw, origin) for raw in profiles], origin)


def load_library(path: str | Path | None = None,
                 extra: Sequence[str | Path] = ()) -> Library:
    """The packaged library, or the one in ``path`` instead of it, plus the profiles of every
    ``extra`` file (an exported set of approved intermediates, say), which may add emotions but
    not redefine one already loaded."""
    base = _load_one(path)
    if not extra:
        return base
    profiles = base.all_profiles()
    origins = [base.origin]
    for more in extra:
        lib = _load_one(more)
        clash = sorted(set(lib) & {str(p.archetype) for p in profiles})
        if clash:
            raise LibraryError(f"{lib.origin}: {', '.join(clash)} is already in the library "
                               f"({', '.join(origins)}); an added file may only add emotions")
        profiles += lib.all_profiles()
        origins.append(lib.origin)
    return Library(profiles, " + ".join(origins))


def _load_one(path: str | Path | None) -> Library:
    if path is None:
        text = resources.files("fapreview.core").joinpath("data/archetypes.json").read_text("utf-8")
        return parse_library(text, PACKAGED)
    return parse_library(read_text(path, "library file", LibraryError), str(Path(path)))
