"""What the engines' exports hold (glTF, ARKit, FACS): named expressions and takes that play them.

An :class:`Expression` is one face to carry over: an approved profile (its range centres), one of
its approved samples, or a distinct frame of a ``.fap`` file, each with the name it has in every
file made from it and its provenance. A :class:`Take` plays expressions over time, frame by frame,
as weights: an approved profile's take is neutral -> apex -> neutral at the export's timing
(:mod:`.animation`, the frames of an animated ``.fap`` file); a ``.fap`` file's take shows its
own frames at its frame rate. The glTF animation and the Live Link Face CSV are both made from the
same takes, so that a character driven by either plays the same frames.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from .animation import Timing
from .errors import FapreviewError
from .fapfile import FapSequence
from .generate import Result
from .library import profile_from_dict
from .profile import centre_value

#: Kinds of expression.
PROFILE, SAMPLE, FRAME, CANDIDATE = "profile", "sample", "frame", "candidate"
#: The most distinct frames a ``.fap`` file may have to become morph targets (each target holds
#: every vertex of the head: about 300 kB).
MAX_DISTINCT_FRAMES = 256


@dataclass(frozen=True)
class Expression:
    """One face to carry into another engine: its unique name, FAP values, what it is (profile,
    sample, frame, candidate), the expression it belongs to (a sample's profile), provenance."""

    name: str
    values: Mapping[int, int]
    kind: str = PROFILE
    of: str | None = None
    provenance: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Take:
    """Expressions played over time: per frame, the weight of each expression named (none: the
    neutral face), at ``fps``."""

    name: str
    fps: int
    frames: tuple[Mapping[str, float], ...]

    @property
    def times(self) -> tuple[float, ...]:
        return tuple(k / self.fps for k in range(len(self.frames)))

    def weights(self, name: str) -> tuple[float, ...]:
        return tuple(frame.get(name, 0.0) for frame in self.frames)


def centres(faps: Mapping[Any, Sequence[int]]) -> dict[int, int]:
    """The range centres of a profile's FAPs (``{"3": [160, 230]}`` or ``{3: (160, 230)}``)."""
    return {int(f): centre_value((int(r[0]), int(r[1]))) for f, r in faps.items()}


def from_profiles(doc: Mapping[str, Any], origin: str, samples: bool = False) -> list[Expression]:
    """The profiles of a profile set (an export's ``profiles.json``, or any library file), each
    checked as a library profile; with ``samples``, also each sample of theirs marked approved."""
    entries = doc.get("profiles")
    if not isinstance(entries, list) or not entries:
        raise FapreviewError(f"{origin}: holds no profiles")
    out: list[Expression] = []
    for k, raw in enumerate(entries):
        profile = profile_from_dict(raw, f"{origin}: profile {k}")
        provenance = {"id": profile.name, "archetype": profile.archetype,
                      "provenance": dict(profile.provenance)}
        if isinstance(raw.get("review"), Mapping):
            provenance["review"] = dict(raw["review"])
        out.append(Expression(profile.name, centres(profile.faps), PROFILE, None, provenance))
        if samples:
            out.extend(_approved_samples(raw, profile.name, origin))
    _check_unique(out, origin)
    return out


def _approved_samples(raw: Mapping[str, Any], name: str, origin: str) -> list[Expression]:
    from .jsonio import values_from_dict

    out = []
    for s in raw.get("samples") or []:
        if not isinstance(s, Mapping) or s.get("status") != "approved":
            continue
        try:
            index = int(s["index"])
            values = dict(values_from_dict(s["values"]))
        except (KeyError, TypeError, ValueError, FapreviewError) as err:
            raise FapreviewError(f"{origin}: profile {name}: a sample is malformed ({err})") from None
        out.append(Expression(f"{name}/sample{index + 1}", values, SAMPLE, name,
                              {"seed": s.get("seed"), "index": index, "status": "approved"}))
    return out


def from_result(result: Result, samples: bool = False) -> list[Expression]:
    """The candidates of a generated result (``generate --json``), named by their ids, at their
    range centres; with ``samples``, each of their samples too."""
    label = result.request.label.token
    out: list[Expression] = []
    for c in result.candidates:
        name = f"{label}/{c.id}"
        out.append(Expression(name, centres(c.faps), CANDIDATE, None,
                              {"request": result.request.as_dict(), "candidate": c.id,
                               "provenance": dict(c.profile.provenance), "note": "not reviewed"}))
        if samples:
            out.extend(Expression(f"{name}/sample{k + 1}", dict(s.values), SAMPLE, name, {"seed": s.seed})
                       for k, s in enumerate(c.samples))
    _check_unique(out, "the result")
    return out


def from_fap(seq: FapSequence, origin: str) -> tuple[list[Expression], Take]:
    """A ``.fap`` file's distinct frames other than the neutral face (named ``NAME/frameK``, K
    its first frame), and the take that plays the file with them."""
    first: dict[tuple[tuple[int, float], ...], str] = {}
    out: list[Expression] = []
    frames: list[Mapping[str, float]] = []
    for frame in seq.frames:
        key = tuple(sorted((f, v) for f, v in frame.values.items() if v))
        if not key:
            frames.append({})
            continue
        if key not in first:
            if len(first) == MAX_DISTINCT_FRAMES:
                raise FapreviewError(f"{origin} has more than {MAX_DISTINCT_FRAMES} distinct frames, "
                                     "more than a glTF file of morph targets should hold; convert a "
                                     "shorter file")
            first[key] = f"{seq.name}/frame{frame.number}"
            out.append(Expression(first[key], {f: round(v) for f, v in key}, FRAME, None,
                                  {"file": seq.name, "frame": frame.number, "fps": seq.fps}))
        frames.append({first[key]: 1.0})
    return out, Take(seq.name, seq.fps, tuple(frames))


def profile_takes(expressions: Sequence[Expression], timing: Timing) -> list[Take]:
    """Per profile (and candidate), neutral -> apex -> neutral at ``timing``: the envelope every
    frame of an animated ``.fap`` file follows."""
    envelope = timing.envelope()
    return [Take(e.name, timing.fps, tuple({e.name: w} if w else {} for w in envelope))
            for e in expressions if e.kind in (PROFILE, CANDIDATE)]


def _check_unique(expressions: Sequence[Expression], origin: str) -> None:
    seen: set[str] = set()
    for e in expressions:
        if e.name in seen:
            raise FapreviewError(f"{origin}: two profiles are named {e.name!r}; every name must be distinct")
        seen.add(e.name)
