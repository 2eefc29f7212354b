"""From a request (a word or a wheel point) to candidate profiles with traces and samples.

This is the one place where the lexicon, the library, the wheel and the rules meet; the command
line, the store and the app all call :func:`generate`, so they cannot disagree about a candidate.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from types import MappingProxyType
from typing import Any, Literal, NamedTuple

from . import rules, ruleset, wheel
from .errors import RuleError, brief
from .lexicon import Entry, Lexicon, check_term
from .library import Library
from .numbers import real_in
from .profile import Profile, Range
from .rules import Factors, TraceEntry
from .ruleset import Params, RuleSet, RuleSetError
from .sampling import DEFAULT_SIGMA_DIVISOR, sample_seed, sample_values

Weights = Literal["proximity", "as-printed"]
Activation = Literal["shifted", "signed", "magnitude"]
WEIGHTS: tuple[str, ...] = ("proximity", "as-printed")
ACTIVATIONS: tuple[str, ...] = ("shifted", "signed", "magnitude")
ANGLES: tuple[str, ...] = ("atan2", "atan")
#: The rule 2 length factor goes up to this (the paper's reading is 1/3, fapreview's 1).
MAX_LENGTH_FACTOR = 10.0
#: sigma = length / divisor, the divisor from the whole length (1) to a hundredth of it.
SIGMA_DIVISORS = (1.0, 100.0)
#: The most candidates (pairs of profiles) and samples one request may make.
MAX_CANDIDATES = 1000
MAX_SAMPLES = 100_000


def _real_in(value: Any, what: str, lo: float, hi: float, lo_open: bool = False) -> None:
    """Refuse ``value`` unless it is a number in [lo, hi] (or (lo, hi] with ``lo_open``)."""
    if not real_in(value, lo, hi, lo_open=lo_open):
        shown = f"{value:g}" if isinstance(value, float) else brief(value)
        span = f"more than {lo:g} and at most {hi:g}" if lo_open else f"from {lo:g} to {hi:g}"
        raise RuleError(f"the {what} must be a number {span}, got {shown}")


@dataclass(frozen=True)
class Options:
    """Every choice the paper leaves open, as an option; the defaults are fapreview's reading
    (docs/method.md, the table at its top). The rules' numbers are a rule set
    (:mod:`fapreview.core.ruleset`, docs/rules.md): given by ``rules``, or else the one that
    ``weights``, ``activation``, ``angle`` and ``length_factor`` have always meant
    (:attr:`rule_set`)."""

    weights: Weights = "proximity"
    activation: Activation = "shifted"
    angle: wheel.AngleForm = "atan2"
    length_factor: float = 1.0
    clamp: bool = False
    samples: int = 4
    seed: int = 0
    sigma_divisor: float = DEFAULT_SIGMA_DIVISOR
    rules: RuleSet | None = None

    def __post_init__(self) -> None:
        if self.weights not in WEIGHTS:
            raise RuleError(f"weights must be one of {', '.join(WEIGHTS)}, got {brief(self.weights)}")
        if self.activation not in ACTIVATIONS:
            raise RuleError(
                f"activation must be one of {', '.join(ACTIVATIONS)}, got {brief(self.activation)}")
        if self.angle not in ANGLES:
            raise RuleError(f"angle must be one of {', '.join(ANGLES)}, got {brief(self.angle)}")
        _real_in(self.length_factor, "length factor", 0.0, MAX_LENGTH_FACTOR, lo_open=True)
        if not isinstance(self.clamp, bool):
            raise RuleError(f"clamp is true or false, got {brief(self.clamp)}")
        if isinstance(self.samples, bool) or not isinstance(self.samples, int) \
                or not 0 <= self.samples <= 1000:
            raise RuleError(f"samples per candidate must be 0-1000, got {brief(self.samples)}")
        sample_seed(self.seed, 0, 0)  # validates the seed
        _real_in(self.sigma_divisor, "sigma divisor", *SIGMA_DIVISORS)
        if self.rules is not None:
            self._take_rules(self.rules)

    def _take_rules(self, given: Any) -> None:
        """Keep a rule set, or the options that mean it when some do, so that one set of
        candidates has one request (and the store's test for a stored request sees it)."""
        try:
            found = ruleset.from_request_dict(given)
        except RuleSetError as err:
            raise RuleError(str(err)) from None
        plain = {f: getattr(Options, f) for f in ("weights", "activation", "angle", "length_factor")}
        if any(getattr(self, f) != v for f, v in plain.items()):
            raise RuleError("a request takes either a rule set or the options weights, "
                            "activation, angle and length factor, not both")
        same = ruleset.as_options(found)
        for name, value in (same or {}).items():
            object.__setattr__(self, name, value)
        object.__setattr__(self, "rules", None if same is not None else found)

    @property
    def rule_set(self) -> RuleSet:
        """The rule set these options generate with."""
        if self.rules is not None:
            return self.rules
        return ruleset.from_options(self.weights, self.activation, self.angle, self.length_factor)

    @classmethod
    def literal(cls, **overrides: Any) -> Options:
        """The paper's printed formulas: tan^-1(a/e), w1 = t, signed ratios, s = 1/3 t(X)."""
        base = dict(weights="as-printed", activation="signed", angle="atan", length_factor=1 / 3)
        return cls(**{**base, **overrides})

    def as_dict(self) -> dict[str, Any]:
        """The options as requests record them; ``rules`` only when a set other than the
        options' own made the candidates (so that every earlier request keeps its form)."""
        out = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "rules"}
        if self.rules is not None:
            out["rules"] = self.rules.request_dict()
        return out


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
        if self.term is not None:
            check_term(self.term, RuleError)
        if has_point:
            if self.activation is None or self.evaluation is None:
                raise RuleError("a point needs both activation and evaluation")
            for name, v in (("activation", self.activation), ("evaluation", self.evaluation)):
                problem = wheel.scale_problem(v, name)
                if problem:
                    raise RuleError(problem)
        if self.pair is not None:
            if not isinstance(self.pair, (tuple, list)) or len(self.pair) != 2 \
                    or not all(isinstance(a, str) and a for a in self.pair) or self.pair[0] == self.pair[1]:
                raise RuleError(f"a pair names two different emotions, got {brief(self.pair)}")
            object.__setattr__(self, "pair", tuple(self.pair))
        if not isinstance(self.options, Options):
            raise RuleError(f"a request's options are Options, not {type(self.options).__name__}")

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


def scale_name(rule_set: RuleSet, params: Params) -> str:
    """How a message names the activation scale: as the option does, when one does."""
    shift = params.activation_shift
    if rule_set.magnitude:
        return "activation='magnitude'" if shift == 0 else f"magnitudes shifted by {shift:g}"
    named = {4.0: "activation='shifted'", 0.0: "activation='signed'"}
    return named.get(shift, f"an activation shift of {shift:g}")


def ratio(a_i: float, a_arch: float, rule_set: RuleSet, params: Params, name: str) -> float:
    """r = act(a_I) / act(a_A): how much stronger the intermediate is than the archetype. A ratio
    of 0 is refused: it scales every FAP to 0, and the neutral face must never pass as a word."""
    denominator = params.act(a_arch, rule_set.magnitude)
    if denominator == 0:
        raise RuleError(
            f"the activation ratio for {name} divides by zero under "
            f"{scale_name(rule_set, params)} (its activation is 0); use the shifted activation "
            "scale").answered_by("activation=shifted")
    numerator = params.act(a_i, rule_set.magnitude)
    if numerator == 0:
        raise RuleError(
            f"the activation ratio for {name} is 0 under {scale_name(rule_set, params)} (the "
            "point's activation is 0): every FAP would be 0, the neutral face; use the shifted "
            "activation scale").answered_by("activation=shifted")
    return numerator / denominator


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


def with_samples(candidate: Candidate, m: int, options: Options) -> Candidate:
    """``candidate`` (the request's ``m``-th) with its Gaussian samples, sample k drawn from
    ``sample_seed(seed, m, k)``."""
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
    form = request.options.rule_set.angle
    anchors = [(a, wheel.angle(e.activation, e.evaluation, form))  # type: ignore[arg-type]
               for a, e in lexicon.anchors.items() if a in library]
    if form == "atan":
        raise RuleError("the literal angle tan^-1(a/e) cannot find adjacent archetypes on the "
                        "wheel (opposite quadrants coincide); name the pair").answered_by("pair")
    return wheel.adjacent_pair(omega, anchors), "adjacent on the wheel"


def rules_record(rule_set: RuleSet, override: str | None) -> dict[str, Any]:
    """Which rule set made a candidate, as its provenance and its request's context say: name
    and digest, and the pair or category whose own parameters it used, if any."""
    out: dict[str, Any] = {"name": rule_set.name, "digest": rule_set.digest}
    if override is not None:
        out["override"] = override
    return out


def generate(request: Request, lexicon: Lexicon, library: Library) -> Result:
    """All candidate profiles for ``request``: one per pair of profiles (k, l), with samples."""
    rule_set = request.options.rule_set
    form: wheel.AngleForm = rule_set.angle  # type: ignore[assignment]
    a_i, e_i, entry = _point(request, lexicon)
    context: dict[str, Any] = {"activation": a_i, "evaluation": e_i,
                               "strength": wheel.strength(a_i, e_i)}
    if request.pair is None and entry is not None and entry.category is not None:
        on = (entry.category, lexicon.anchor(entry.category))
        return _same_category(request, lexicon, library, on, context, entry.term)

    omega_i = wheel.angle(a_i, e_i, form)
    (a1, a2), why = choose_pair(request, lexicon, library, entry, omega_i)
    library.profiles_of(a1), library.profiles_of(a2)  # an emotion the library lacks, first
    e1, e2 = (position(lexicon, library.wheel_emotion(a)) for a in (a1, a2))
    omega1 = wheel.angle(e1.activation, e1.evaluation, form)
    omega2 = wheel.angle(e2.activation, e2.evaluation, form)
    context.update({"pair": [a1, a2], "pair_reason": why, "omega": omega_i})
    for arch, anchor, omega in ((a1, e1, omega1), (a2, e2, omega2)):
        if wheel.same_angle(omega_i, omega):
            return _same_category(request, lexicon, library, (arch, anchor), context, None)
    params, override = rule_set.params_for((a1, a2))
    t, notes = _arc_position(omega_i, (a1, omega1), (a2, omega2), request.options)
    w1, w2 = params.weights(t)
    r1 = ratio(a_i, e1.activation, rule_set, params, a1)
    r2 = ratio(a_i, e2.activation, rule_set, params, a2)
    factors = Factors(r1, r2, w1, w2, params.length_factor, notes, params.rule4_factor,
                      MappingProxyType(params.as_dict()))
    context.update({"mode": "pair", "omega1": omega1, "omega2": omega2, "t": t, "r1": r1,
                    "r2": r2, "w1": w1, "w2": w2, "notes": list(notes),
                    "activation1": e1.activation, "activation2": e2.activation,
                    "rules": rules_record(rule_set, override)})
    made = _pair_candidates(request, library, (a1, a2), factors, context["rules"])
    return _result(request, made, context, lexicon, library)


def _arc_position(omega_i: float, start: tuple[str, float], end: tuple[str, float],
                  opts: Options) -> tuple[float, tuple[str, ...]]:
    """t along the arc from ``start`` to ``end`` (each an emotion and its angle), clamped to
    [0, 1] with a note when asked; a point off the arc is an error otherwise."""
    (a1, omega1), (a2, omega2) = start, end
    form: wheel.AngleForm = opts.rule_set.angle  # type: ignore[assignment]
    t = wheel.arc_between(omega1, omega2, form).position(omega_i, form)
    notes: tuple[str, ...] = ()
    if not -1e-9 <= t <= 1 + 1e-9:
        where = (f"the point's angle {omega_i:.1f} deg is not on the arc from {a1} "
                 f"({omega1:.1f} deg) to {a2} ({omega2:.1f} deg)")
        if not opts.clamp:
            raise RuleError(f"{where}; name another pair, or clamp the point to the arc's nearer "
                            "end").answered_by("pair", "clamp")
        notes = (f"t = {t:.3f} clamped to {min(max(t, 0.0), 1.0):.0f}: {where}",)
    return min(max(t, 0.0), 1.0), notes


def _same_category(request: Request, lexicon: Lexicon, library: Library, on: tuple[str, Entry],
                   context: dict[str, Any], word: str | None) -> Result:
    """The same-category rule: archetype ``on``'s own profiles scaled by the activation ratio
    (with the rule set's power), for a ``word`` of its category (terrified from fear), or, when
    ``word`` is None, for a point exactly on its angle, which is not between two archetypes
    (docs/method.md 3.1; a note says so)."""
    arch, anchor = on
    rule_set = request.options.rule_set
    params, override = rule_set.params_for((arch,))
    r = ratio(context["activation"], anchor.activation, rule_set, params, arch)
    notes: tuple[str, ...] = ()
    if word is None:
        notes = (f"the point lies on {arch}'s angle ({context['omega']:.1f} deg): it is not "
                 f"between two archetypes, so {arch}'s own profiles are scaled by r = {r:.3f} "
                 "(the same-category rule, docs/method.md 3.1)",)
        context["notes"] = list(notes)
    context.update({"mode": "same category", "category": arch, "anchor": anchor.term, "r": r,
                    "anchor_activation": anchor.activation,
                    "rules": rules_record(rule_set, override)})
    profiles = library.profiles_of(arch)
    _check_size(len(profiles), request.options)
    label = request.label.token if word is None else word
    by = params.category_scale(r)
    used = MappingProxyType(params.as_dict())
    made = [_made(label, m, rules.same_category(p, r, notes, by, used),
                  ("fapreview same-category rule (docs/method.md 3.3)", context["rules"]), (p,),
                  (arch,), request.options)
            for m, p in enumerate(profiles)]
    return _result(request, made, context, lexicon, library)


def _check_size(n_candidates: int, opts: Options) -> None:
    if n_candidates > MAX_CANDIDATES or n_candidates * opts.samples > MAX_SAMPLES:
        raise RuleError(f"the request would make {n_candidates} candidates of {opts.samples} "
                        f"samples; fapreview makes at most {MAX_CANDIDATES} candidates and "
                        f"{MAX_SAMPLES} samples at once (use fewer profiles or fewer samples)"
                        ).answered_by("samples")


def _made(label: str, m: int, merged: tuple[dict[int, Range], dict[int, TraceEntry]],
          made_by: tuple[str, dict[str, Any]], parents: tuple[Profile, ...],
          pair: tuple[str, ...], opts: Options) -> Candidate:
    """Candidate ``m`` of a request, from the rules' ranges and trace: its profile (named
    ``label``-m, with the profiles it came from, the rules and the rule set that made it), its
    id (``fear0+sadness1``) and its samples."""
    faps, trace = merged
    source, rule_set = made_by
    profile = Profile.create(f"{label}-m{m}", faps, label, m,
                             {"kind": "generated", "source": source,
                              "from": [p.name for p in parents], "rules": rule_set})
    cid = "+".join(f"{a}{p.index}" for a, p in zip(pair, parents, strict=True))
    cand = Candidate(cid, pair, tuple(p.index or 0 for p in parents), profile,
                     MappingProxyType(trace))
    return with_samples(cand, m, opts)


def _pair_candidates(request: Request, library: Library, pair: tuple[str, str],
                     factors: Factors, rule_set: dict[str, Any]) -> list[Candidate]:
    (a1, a2), opts, label = pair, request.options, request.label.token
    p1s, p2s = library.profiles_of(a1), library.profiles_of(a2)
    _check_size(len(p1s) * len(p2s), opts)
    candidates: list[Candidate] = []
    for p1 in p1s:
        for p2 in p2s:
            candidates.append(_made(label, len(candidates), rules.merge(p1, p2, factors),
                                    ("fapreview rules (docs/method.md 3)", rule_set), (p1, p2), pair,
                                    opts))
    return candidates


def _result(request: Request, candidates: list[Candidate], context: dict[str, Any],
            lexicon: Lexicon, library: Library) -> Result:
    """The result, with every candidate that came out as the neutral face (each FAP 0 or
    dropped) noted in the context and its trace; when all of them did, an error: the neutral
    face must never pass as the word."""
    neutral = [i for i, c in enumerate(candidates) if not any(lo or hi for lo, hi in c.faps.values())]
    if candidates and len(neutral) == len(candidates):
        raise RuleError(f"every candidate for {request.label.text} comes out as the neutral face "
                        "(each FAP 0 or dropped): the activation ratios are too small to move the "
                        "face; use the shifted activation scale or another point"
                        ).answered_by("activation=shifted")
    for i in neutral:
        c = candidates[i]
        note = f"candidate {c.id} is the neutral face: every FAP is 0 or dropped"
        context["notes"] = [*context.get("notes", []), note]
        trace = {f: replace(e, notes=(*e.notes, note)) for f, e in c.trace.items()}
        candidates[i] = replace(c, trace=MappingProxyType(trace))
    return Result(request, tuple(candidates), MappingProxyType(context), lexicon.digest,
                  library.digest)
