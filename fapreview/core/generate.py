"""From a request (a word or a wheel point) to candidate profiles with traces and samples.

This is the one place where the lexicon, the library, the wheel and the rules meet; the command
line, the store and the app all call :func:`generate`, so they cannot disagree about a candidate.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, replace
from types import MappingProxyType
from typing import Any, Literal, NamedTuple

from . import rules, wheel
from .errors import RuleError
from .lexicon import Entry, Lexicon
from .library import Library
from .profile import Profile
from .rules import Factors, TraceEntry
from .sampling import DEFAULT_SIGMA_DIVISOR, sample_seed, sample_values

Weights = Literal["proximity", "as-printed"]
Activation = Literal["shifted", "signed", "magnitude"]
WEIGHTS: tuple[str, ...] = ("proximity", "as-printed")
ACTIVATIONS: tuple[str, ...] = ("shifted", "signed", "magnitude")
ANGLES: tuple[str, ...] = ("atan2", "atan")
#: act(a) = a + SHIFT puts the paper's -3..+3 activation on a 1..7 scale (always positive).
SHIFT = 4.0


@dataclass(frozen=True)
class Options:
    """Every choice the paper leaves open, as an option; the defaults are fapreview's reading
    (README.md, "How the method is read")."""

    weights: Weights = "proximity"
    activation: Activation = "shifted"
    angle: wheel.AngleForm = "atan2"
    length_factor: float = 1.0
    clamp: bool = False
    samples: int = 4
    seed: int = 0
    sigma_divisor: float = DEFAULT_SIGMA_DIVISOR

    def __post_init__(self) -> None:
        if self.weights not in WEIGHTS:
            raise RuleError(f"weights must be one of {', '.join(WEIGHTS)}, got {self.weights!r}")
        if self.activation not in ACTIVATIONS:
            raise RuleError(
                f"activation must be one of {', '.join(ACTIVATIONS)}, got {self.activation!r}")
        if self.angle not in ANGLES:
            raise RuleError(f"angle must be one of {', '.join(ANGLES)}, got {self.angle!r}")
        if not (math.isfinite(self.length_factor) and self.length_factor > 0):
            raise RuleError(f"the length factor must be positive, got {self.length_factor}")
        if isinstance(self.samples, bool) or not isinstance(self.samples, int) \
                or not 0 <= self.samples <= 1000:
            raise RuleError(f"samples per candidate must be 0-1000, got {self.samples!r}")
        sample_seed(self.seed, 0, 0)  # validates the seed
        if not (math.isfinite(self.sigma_divisor) and self.sigma_divisor > 0):
            raise RuleError(f"the sigma divisor must be positive, got {self.sigma_divisor}")

    @classmethod
    def literal(cls, **overrides: Any) -> Options:
        """The paper's printed formulas: tan^-1(a/e), w1 = t, signed ratios, s = 1/3 t(X)."""
        base = dict(weights="as-printed", activation="signed", angle="atan", length_factor=1 / 3)
        return cls(**{**base, **overrides})

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


class RequestLabel(NamedTuple):
    """What a request is called: ``text`` where people read it (lists, the app, ``review show``),
    ``token`` where it becomes part of a name (output files, profile names, exported profile ids),
    which a point's parentheses, comma and space would spoil."""

    text: str
    token: str


def request_label(term: str | None, activation: float | None,
                  evaluation: float | None) -> RequestLabel:
    """A word is called by itself; a point (a, e) is ``(a, e)`` for people, ``ae_a_e`` in names."""
    if term:
        return RequestLabel(term, term)
    return RequestLabel(f"({activation:g}, {evaluation:g})", f"ae_{activation:g}_{evaluation:g}")


@dataclass(frozen=True)
class Request:
    """A word, or a point (activation, evaluation), with an optional pair named by the user."""

    term: str | None = None
    activation: float | None = None
    evaluation: float | None = None
    pair: tuple[str, str] | None = None
    options: Options = field(default_factory=Options)

    def __post_init__(self) -> None:
        has_point = self.activation is not None or self.evaluation is not None
        if (self.term is None) == (not has_point):
            raise RuleError("a request is either a word or a point (activation, evaluation)")
        if has_point:
            if self.activation is None or self.evaluation is None:
                raise RuleError("a point needs both activation and evaluation")
            for name, v in (("activation", self.activation), ("evaluation", self.evaluation)):
                if not math.isfinite(v):
                    raise RuleError(f"{name} is {v}, not a finite number")
        if self.pair is not None and (len(self.pair) != 2 or self.pair[0] == self.pair[1]):
            raise RuleError(f"a pair names two different emotions, got {self.pair!r}")

    @property
    def label(self) -> RequestLabel:
        return request_label(self.term, self.activation, self.evaluation)

    def as_dict(self) -> dict[str, Any]:
        return {"term": self.term, "activation": self.activation, "evaluation": self.evaluation,
                "pair": list(self.pair) if self.pair else None, "options": self.options.as_dict()}


@dataclass(frozen=True)
class Sample:
    seed: int
    values: Mapping[int, int]

    def as_dict(self) -> dict[str, Any]:
        return {"seed": self.seed, "values": {str(k): v for k, v in sorted(self.values.items())}}


@dataclass(frozen=True)
class Candidate:
    """One candidate profile P_I^(m), from profiles k of A1 and l of A2 (l is None for a word
    of an archetype's own category)."""

    id: str
    pair: tuple[str, ...]
    profiles: tuple[int, ...]
    profile: Profile
    trace: Mapping[int, TraceEntry]
    samples: tuple[Sample, ...] = ()

    @property
    def faps(self) -> Mapping[int, tuple[int, int]]:
        return self.profile.faps


@dataclass(frozen=True)
class Result:
    """Candidates with everything needed to reproduce them (``context``: angles, t, r, w...)."""

    request: Request
    candidates: tuple[Candidate, ...]
    context: Mapping[str, Any]
    lexicon_digest: str
    library_digest: str


def act(a: float, form: Activation) -> float:
    if form == "shifted":
        return a + SHIFT
    if form == "signed":
        return a
    return abs(a)


def ratio(a_i: float, a_arch: float, form: Activation, name: str) -> float:
    """r = act(a_I) / act(a_A): how much stronger the intermediate is than the archetype."""
    denominator = act(a_arch, form)
    if denominator == 0:
        raise RuleError(
            f"the activation ratio for {name} divides by zero under activation={form!r} "
            "(its activation is 0); use --activation shifted"
        )
    return act(a_i, form) / denominator


def position(lexicon: Lexicon, emotion: str) -> Entry:
    """Where an emotion of the library sits: an archetype's anchor word, or the word itself."""
    if emotion in lexicon.anchors:
        return lexicon.anchors[emotion]
    return lexicon.lookup(emotion)


def _point(request: Request, lexicon: Lexicon) -> tuple[float, float, Entry | None]:
    if request.term is not None:
        entry = lexicon.lookup(request.term)
        return entry.activation, entry.evaluation, entry
    assert request.activation is not None and request.evaluation is not None
    return request.activation, request.evaluation, None


def _with_samples(candidate: Candidate, m: int, options: Options) -> Candidate:
    samples = []
    for k in range(options.samples):
        seed = sample_seed(options.seed, m, k)
        samples.append(Sample(seed, sample_values(candidate.profile, seed, options.sigma_divisor)))
    return replace(candidate, samples=tuple(samples))


def choose_pair(request: Request, lexicon: Lexicon, library: Library, entry: Entry | None,
                omega: float) -> tuple[tuple[str, str], str]:
    """The pair and why: named by the user, named by the word, or adjacent on the wheel."""
    if request.pair is not None:
        return request.pair, "named by the user"
    if entry is not None and entry.pair is not None:
        return entry.pair, f"named by the lexicon entry {entry.term!r}"
    anchors = [(a, wheel.angle(e.activation, e.evaluation, request.options.angle))
               for a, e in lexicon.anchors.items() if a in library]
    if request.options.angle == "atan":
        raise RuleError("the literal angle tan^-1(a/e) cannot find adjacent archetypes on the "
                        "wheel (opposite quadrants coincide); name the pair with --pair")
    return wheel.adjacent_pair(omega, anchors), "adjacent on the wheel"


def generate(request: Request, lexicon: Lexicon, library: Library) -> Result:
    """All candidate profiles for ``request``: one per pair of profiles (k, l), with samples."""
    opts = request.options
    a_i, e_i, entry = _point(request, lexicon)
    context: dict[str, Any] = {"activation": a_i, "evaluation": e_i,
                               "strength": wheel.strength(a_i, e_i)}
    if request.pair is None and entry is not None and entry.category is not None:
        return _same_category(request, lexicon, library, entry, context)

    omega_i = wheel.angle(a_i, e_i, opts.angle)
    (a1, a2), why = choose_pair(request, lexicon, library, entry, omega_i)
    p1s, p2s = library.profiles_of(a1), library.profiles_of(a2)
    e1, e2 = position(lexicon, a1), position(lexicon, a2)
    omega1 = wheel.angle(e1.activation, e1.evaluation, opts.angle)
    omega2 = wheel.angle(e2.activation, e2.evaluation, opts.angle)
    arc = wheel.arc_between(omega1, omega2, opts.angle)
    t = arc.position(omega_i, opts.angle)
    notes: tuple[str, ...] = ()
    if not -1e-9 <= t <= 1 + 1e-9:
        where = (f"the point's angle {omega_i:.1f} deg is not on the arc from {a1} "
                 f"({omega1:.1f} deg) to {a2} ({omega2:.1f} deg)")
        if not opts.clamp:
            raise RuleError(f"{where}; name another pair, or clamp with --clamp")
        notes = (f"t = {t:.3f} clamped to {min(max(t, 0.0), 1.0):.0f}: {where}",)
        t = min(max(t, 0.0), 1.0)
    t = min(max(t, 0.0), 1.0)
    w1, w2 = (1.0 - t, t) if opts.weights == "proximity" else (t, 1.0 - t)
    r1 = ratio(a_i, e1.activation, opts.activation, a1)
    r2 = ratio(a_i, e2.activation, opts.activation, a2)
    factors = Factors(r1, r2, w1, w2, opts.length_factor, notes)
    context.update({"mode": "pair", "pair": [a1, a2], "pair_reason": why, "omega": omega_i,
                    "omega1": omega1, "omega2": omega2, "t": t, "r1": r1, "r2": r2,
                    "w1": w1, "w2": w2, "notes": list(notes)})
    label = request.label.token
    candidates = []
    for p1 in p1s:
        for p2 in p2s:
            faps, trace = rules.merge(p1, p2, factors)
            m = len(candidates)
            profile = Profile.create(
                f"{label}-m{m}", faps, label, m,
                {"kind": "generated", "source": "fapreview rules (METHOD.md 3)",
                 "from": [p1.name, p2.name]})
            cid = f"{a1}{p1.index}+{a2}{p2.index}"
            cand = Candidate(cid, (a1, a2), (p1.index or 0, p2.index or 0), profile,
                             MappingProxyType(trace))
            candidates.append(_with_samples(cand, m, opts))
    return Result(request, tuple(candidates), MappingProxyType(context), lexicon.digest,
                  library.digest)


def _same_category(request: Request, lexicon: Lexicon, library: Library, entry: Entry,
                   context: dict[str, Any]) -> Result:
    assert entry.category is not None
    arch = entry.category
    anchor = lexicon.anchor(arch)
    r = ratio(entry.activation, anchor.activation, request.options.activation, arch)
    context.update({"mode": "same category", "category": arch, "anchor": anchor.term, "r": r})
    candidates = []
    for p in library.profiles_of(arch):
        faps, trace = rules.same_category(p, r)
        m = len(candidates)
        profile = Profile.create(
            f"{entry.term}-m{m}", faps, entry.term, m,
            {"kind": "generated", "source": "fapreview same-category rule (METHOD.md 3.3)",
             "from": [p.name]})
        cand = Candidate(f"{arch}{p.index}", (arch,), (p.index or 0,), profile,
                         MappingProxyType(trace))
        candidates.append(_with_samples(cand, m, request.options))
    return Result(request, tuple(candidates), MappingProxyType(context), lexicon.digest,
                  library.digest)
