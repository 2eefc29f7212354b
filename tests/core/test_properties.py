"""Invariants of the rules and the sampler, over generated profiles and requests."""

from hypothesis import given, settings, strategies as st

from fapreview.core import rules
from fapreview.core.errors import RuleError
from fapreview.core.faps import LOW_LEVEL, UNIDIRECTIONAL
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
from fapreview.core.profile import Profile
from fapreview.core.rules import Factors
from fapreview.core.sampling import sample_values
from fapreview.core.values import BOUNDS

LEXICON, LIBRARY = load_lexicon(), load_library()


@st.composite
def ranges(draw, fap):
    lo_min = 0 if fap in UNIDIRECTIONAL else -2000
    lo = draw(st.integers(lo_min, 2000))
    hi = draw(st.integers(lo, min(lo + 1500, BOUNDS[fap])))  # within the bound (issue #13)
    return lo, hi


@st.composite
def profiles(draw, name="p"):
    faps = draw(st.lists(st.sampled_from(LOW_LEVEL), min_size=1, max_size=12, unique=True))
    return Profile.create(name, {f: draw(ranges(f)) for f in faps})


ratios = st.floats(-3, 3, allow_nan=False).filter(lambda r: abs(r) > 1e-3)
weights = st.floats(0, 1, allow_nan=False)


def well_formed(faps):
    for fap, (lo, hi) in faps.items():
        assert isinstance(lo, int) and isinstance(hi, int)
        assert lo <= hi
        if fap in UNIDIRECTIONAL:
            assert lo >= 0


@given(profiles("a"), profiles("b"), ratios, ratios, weights)
def test_merge_is_well_formed_and_symmetric(p1, p2, r1, r2, w):
    faps, trace = rules.merge(p1, p2, Factors(r1, r2, 1 - w, w))
    well_formed(faps)
    Profile.create("out", faps)  # validates
    swapped, _ = rules.merge(p2, p1, Factors(r2, r1, w, 1 - w))
    assert swapped == faps
    assert set(trace) == set(p1.faps) | set(p2.faps)


@given(profiles("a"), profiles("b"), weights)
def test_rule2_with_unit_ratios_lies_between_inputs(p1, p2, w):
    faps, trace = rules.merge(p1, p2, Factors(1.0, 1.0, 1 - w, w))
    for fap, entry in trace.items():
        if entry.rule != rules.RULE2:
            continue
        x1, x2 = entry.inputs
        assert x1 is not None and x2 is not None  # rule 2 merges two ranges
        (lo1, hi1), (lo2, hi2) = x1, x2
        lo, hi = faps[fap]
        assert min(lo1, lo2) <= lo <= max(lo1, lo2)
        assert min(hi1, hi2) <= hi <= max(hi1, hi2)


@settings(max_examples=60, deadline=None)
@given(st.floats(-3, 3), st.floats(-3, 3), st.sampled_from(["shifted", "magnitude"]),
       st.sampled_from(["proximity", "as-printed"]))
def test_every_generated_range_is_well_formed(a, e, activation, weights_form):
    if abs(a) < 1e-6 and abs(e) < 1e-6:
        return
    opts = Options(activation=activation, weights=weights_form, samples=1)
    try:
        result = generate(Request(activation=a, evaluation=e, options=opts), LEXICON, LIBRARY)
    except RuleError:
        return  # e.g. magnitude with a zero activation ratio denominator: a clear error is fine
    for c in result.candidates:
        well_formed(c.faps)
        for s in c.samples:
            assert set(s.values) == set(c.faps)


@given(st.sampled_from(sorted(LEXICON)), st.sampled_from(sorted(LEXICON)))
def test_swapping_the_pair_gives_the_same_profiles(word, _):
    entry = LEXICON[word]
    result = None
    for pair in (("fear", "sadness"), ("anger", "disgust"), ("joy", "surprise")):
        try:
            ab = generate(Request(term=word, pair=pair, options=Options(samples=0, clamp=True)),
                          LEXICON, LIBRARY)
            ba = generate(Request(term=word, pair=pair[::-1], options=Options(samples=0, clamp=True)),
                          LEXICON, LIBRARY)
        except RuleError:
            continue
        result = ab
        one = {c.profiles: dict(c.faps) for c in ab.candidates}
        other = {c.profiles[::-1]: dict(c.faps) for c in ba.candidates}
        assert one == other, (entry.term, pair)
    assert result is not None


@given(profiles(), st.integers(0, 2**32 - 1), st.floats(1, 20))
def test_samples_stay_inside_and_repeat(p, seed, divisor):
    values = sample_values(p, seed, divisor)
    assert set(values) == set(p.faps)
    for fap, v in values.items():
        lo, hi = p.faps[fap]
        assert isinstance(v, int) and lo <= v <= hi
    assert dict(sample_values(p, seed, divisor)) == dict(values)
