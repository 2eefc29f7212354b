"""What a correction makes, as data: the revision of a candidate (its trace, its fresh samples,
where it came from) and the corrected profile of the archetype library (its name, its place on
the wheel, its provenance).

Pure and shared by the store (which keeps them) and the command line and the app (which show
them), so that a revision means the same thing wherever it is made: the corrected ranges come
from :meth:`fapreview.core.correction.Correction.revise`, the samples from the same Gaussian
sampling as the rules' candidates, with a seed that is recorded.
"""

from __future__ import annotations

import secrets
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from .correction import FapChange
from .errors import FapreviewError, LibraryError, brief
from .generate import Options, Sample
from .library import CORRECTED, Library, profile_to_dict, wheel_archetype
from .profile import Profile, Range, fap_key
from .rules import TraceEntry
from .sampling import DEFAULT_PAIR_DRAWS, sample_seed, sample_values

#: The rule a corrected FAP's trace names, so that the FAP table says an expert set it.
CORRECTION_RULE = "correction"


def revision_name(root: str, revision_id: int) -> str:
    """``fear0+sadness0.r5``, ``sadness-0.r3``: the revision ``revision_id`` of a chain that
    starts at ``root`` (the rules' candidate or the library profile). The store's row id makes
    the name unique on every engine without a race between two reviewers."""
    return f"{root}.r{int(revision_id)}"


# ------------------------------------------------------------------------------------ samples


def draw_options(samples: int, seed: int | None, sigma_divisor: float) -> tuple[int, int, float]:
    """The samples, seed and sigma divisor of a revision, checked as the core checks a request's
    (the same limits and messages); a seed of None draws one, which is then recorded."""
    chosen = secrets.randbits(63) if seed is None else seed
    opts = Options(samples=samples, seed=chosen, sigma_divisor=sigma_divisor)
    return opts.samples, opts.seed, float(opts.sigma_divisor)


#: How a revision's fresh samples draw a left/right pair (recorded in its provenance).
REVISION_PAIR_DRAWS = DEFAULT_PAIR_DRAWS


def fresh_samples(profile: Profile, samples: int, seed: int, sigma_divisor: float,
                  edited: Mapping[int, int] | None = None,
                  edited_seed: int = 0) -> tuple[Sample, ...]:
    """The revision's samples: the sample on screen as the expert edited it first (when values
    were edited; it keeps the seed of the sample it was), then ``samples`` Gaussian draws of the
    corrected ranges, sample k from ``sample_seed(seed, 0, k)``, a left/right pair drawn as
    :data:`REVISION_PAIR_DRAWS`."""
    drawn = tuple(Sample(s, sample_values(profile, s, sigma_divisor, REVISION_PAIR_DRAWS))
                  for s in (sample_seed(seed, 0, k) for k in range(samples)))
    if edited is None:
        return drawn
    return (Sample(edited_seed, dict(sorted(edited.items()))),) + drawn


# -------------------------------------------------------------------------------------- trace


def revision_trace(parent: Mapping[int, TraceEntry], changes: Sequence[FapChange],
                   note: str) -> dict[int, TraceEntry]:
    """The parent's trace with every changed FAP's entry replaced by the correction's: its rule
    is :data:`CORRECTION_RULE`, its input the range before, its result the range after (None:
    dropped), and ``note`` says who changed it and why. Unchanged FAPs keep the rules' entries."""
    trace = dict(parent)
    for change in changes:
        trace[change.fap] = TraceEntry(change.fap, CORRECTION_RULE, (change.before, None),
                                       (None, None), (None, None), None, change.after, (note,))
    return dict(sorted(trace.items()))


def changes_to_list(changes: Iterable[FapChange]) -> list[dict[str, Any]]:
    return [c.as_dict() for c in changes]


def changes_from_list(raw: Any) -> tuple[FapChange, ...]:
    """The FAP diff as stored (:meth:`FapChange.as_dict` per FAP) back as changes."""
    if not isinstance(raw, list):
        raise FapreviewError(f"a revision's changes are a list, got {brief(raw)}")
    out = []
    for item in raw:
        if not isinstance(item, Mapping):
            raise FapreviewError(f"a revision's change is an object, got {brief(item)}")
        out.append(FapChange(fap_key(item.get("fap"), "the revision"), _range(item.get("before")),
                             _range(item.get("after"))))
    return tuple(out)


def _range(raw: Any) -> Range | None:
    if raw is None:
        return None
    if isinstance(raw, list) and len(raw) == 2 and all(type(v) is int for v in raw):
        return (raw[0], raw[1])
    raise FapreviewError(f"a revision's range is [lo, hi] or null, got {brief(raw)}")


# ----------------------------------------------------------------- corrected library profiles


def chain_root(profile: Profile) -> str:
    """The library profile a chain of corrections starts from (``sadness-0``)."""
    prov = profile.provenance
    if prov.get("kind") == CORRECTED and isinstance(prov.get("root"), str):
        return str(prov["root"])
    return profile.name


def corrected_profile(revision_id: int, parent: Mapping[str, Any], faps: Mapping[int, Range],
                      who: tuple[str, str], reason: str,
                      changes: Sequence[FapChange]) -> Profile:
    """A profile of the library as an expert corrected it: named ``ROOT.rN`` after its chain's
    first profile and the store's row, an emotion of its own (index 0) whose place on the wheel is
    the corrected archetype's, and a provenance that says who corrected what, when and why, with
    the parent profile as it was (``parent``: the library's JSON form of it). ``who``: the
    reviewer and the time."""
    reviewer, created = who
    before = Profile.create(str(parent["id"]), parent["faps"], parent.get("archetype"),
                            parent.get("index"), parent.get("provenance") or {})
    name = revision_name(chain_root(before), revision_id)
    provenance = {
        "kind": CORRECTED,
        "source": f"corrected by {reviewer} from {before.name}: {reason}",
        "corrected_from": before.name,
        "root": chain_root(before),
        "archetype": wheel_archetype(before),
        "reviewer": reviewer,
        "at": created,
        "reason": reason,
        "changes": changes_to_list(changes),
        "parent": dict(parent),
        "store_revision": int(revision_id),
    }
    return Profile.create(name, faps, name, 0, provenance)


def parent_record(profile: Profile) -> dict[str, Any]:
    """The parent of a library correction as the store keeps it: the library's JSON form."""
    return profile_to_dict(profile)


def with_profiles(library: Library, added: Sequence[Profile], origin: str) -> Library:
    """``library`` with the ``added`` profiles (each an emotion of its own: the store's corrected
    profiles), those it holds already under the same name and ranges left out; a different
    profile under a name the library uses is refused, since one of the two would be lost."""
    held = {p.name: p for p in library.all_profiles()}
    new = []
    for profile in added:
        same = held.get(profile.name)
        if same is None:
            new.append(profile)
        elif dict(same.faps) != dict(profile.faps):
            raise LibraryError(f"{origin}: the corrected profile {profile.name} differs from the "
                               f"library's profile of that name ({library.origin}); load one of "
                               "them only")
    if not new:
        return library
    return Library(library.all_profiles() + new, f"{library.origin} + {origin}")

