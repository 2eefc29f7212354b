"""Gaussian samples: near the centre, seeded, and the same on every machine."""

import statistics

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fapreview.core.errors import RuleError
from fapreview.core.generate import Options, Request, generate
from fapreview.core.profile import Profile
from fapreview.core.sampling import sample_seed, sample_values, value_at, z_score

WIDE = Profile.create("wide", {31: (0, 600)})


def test_values_cluster_at_the_centre_with_sigma_length_over_6():
    values = [sample_values(WIDE, seed)[31] for seed in range(2000)]
    assert statistics.mean(values) == pytest.approx(300, abs=5)
    # sigma = 600 / 6 = 100, a little less after truncation at 3 sigma
    assert 90 < statistics.pstdev(values) < 101


def test_sigma_divisor_is_an_option():
    narrow = [sample_values(WIDE, s, sigma_divisor=20)[31] for s in range(500)]
    assert statistics.pstdev(narrow) < 35  # sigma 30
    with pytest.raises(RuleError, match="sigma divisor"):
        sample_values(WIDE, 0, sigma_divisor=0)


def test_degenerate_range_gives_its_value():
    assert dict(sample_values(Profile.create("p", {3: (120, 120)}), 5)) == {3: 120}


def test_the_same_on_every_machine():
    # Pinned once: numpy's PCG64 and SeedSequence streams are stable across platforms and
    # releases by numpy's policy; a change here means samples stored by others would not redraw.
    assert sample_seed(0, 0, 0) == 2968811710
    assert dict(sample_values(Profile.create("p", {3: (137, 192), 31: (130, 258)}), 2968811710)) \
        == {3: 164, 31: 250}


def test_each_sample_has_its_own_recorded_seed(lexicon, library):
    result = generate(Request(term="depressed", options=Options(samples=3, seed=11)),
                      lexicon, library)
    c = result.candidates[1]
    assert len({s.seed for s in c.samples}) == 3
    for k, s in enumerate(c.samples):
        assert s.seed == sample_seed(11, 1, k)
        assert sample_values(c.profile, s.seed) == s.values


# --- left/right pairs (#19): one draw per pair by default, independent draws as an option -------

PAIRED = Profile.create("paired", {31: (100, 500), 32: (100, 500), 53: (0, 200), 54: (-100, 300),
                                   3: (0, 400)})


def test_a_pair_asked_alike_is_drawn_alike_by_default():
    for seed in range(200):
        v = sample_values(PAIRED, seed)
        assert v[31] == v[32]


def test_a_pair_shares_its_z_score_each_side_in_its_own_range():
    for seed in range(200):
        v = sample_values(PAIRED, seed)
        z53, z54 = (v[53] - 100) / (200 / 6), (v[54] - 100) / (400 / 6)
        assert z53 == pytest.approx(z54, abs=0.5 / (200 / 6) + 0.5 / (400 / 6))
        assert 0 <= v[53] <= 200 and -100 <= v[54] <= 300


def test_the_first_side_and_the_unpaired_faps_draw_as_before():
    for seed in range(50):
        paired, independent = sample_values(PAIRED, seed), \
            sample_values(PAIRED, seed, pair_draws="independent")
        assert paired[3] == independent[3] and paired[31] == independent[31]


def test_independent_draws_are_kept_as_an_option():
    draws = [sample_values(PAIRED, s, pair_draws="independent") for s in range(200)]
    assert sum(v[31] != v[32] for v in draws) > 150
    with pytest.raises(RuleError, match="pair draws"):
        sample_values(PAIRED, 0, pair_draws="both")


def test_a_fixed_side_leaves_the_other_side_its_own_draw():
    one = Profile.create("one", {31: (200, 200), 32: (100, 500)})
    values = {sample_values(one, s)[32] for s in range(50)}
    assert len(values) > 10


def test_the_request_records_its_pair_draws_and_old_requests_read_as_independent(lexicon, library):
    from fapreview.core.jsonio import request_from_dict
    from fapreview.core.stored import read_request
    assert Options().pair_draws == "paired"
    new = Request(term="worried", options=Options(samples=3, pair_draws="independent"))
    assert request_from_dict(new.as_dict()).options.pair_draws == "independent"
    assert request_from_dict(Request(term="worried").as_dict()).options.pair_draws == "paired"
    old = Request(term="worried").as_dict()
    del old["options"]["pair_draws"]
    assert request_from_dict(old).options.pair_draws == "independent"
    assert read_request(old, "request 1")[0].options.pair_draws == "independent"
    beyond = {**old, "options": {**old["options"], "length_factor": 20.0}}
    assert read_request(beyond, "request 2")[0].options.pair_draws == "independent"
    result = generate(new, lexicon, library)
    for c in result.candidates:
        for s in c.samples:
            assert dict(s.values) == dict(sample_values(c.profile, s.seed, pair_draws="independent"))


@given(lo=st.integers(-2000, 2000), length=st.integers(1, 2000), at=st.floats(0, 1),
       divisor=st.sampled_from([2.0, 4.0, 6.0, 10.0]))
def test_a_value_keeps_its_place_when_its_range_moves(lo, length, at, divisor):
    """z_score and value_at invert each other on a range's integers (the correction editor moves
    a sample with its range so), and put it where centre + z x (length / divisor) says."""
    hi = lo + length
    value = lo + round(at * length)
    z = z_score(value, (lo, hi), divisor)
    assert z == pytest.approx((value - (lo + hi) / 2) / (length / divisor))
    assert value_at(z, (lo, hi), divisor) == value
    moved = (lo + 3 * length, lo + 5 * length)  # twice as long, elsewhere
    want = (moved[0] + moved[1]) / 2 + z * (2 * length) / divisor
    assert abs(value_at(z, moved, divisor) - want) <= 0.5
    assert value_at(z, (7, 7), divisor) == 7 and z_score(7, (7, 7), divisor) == 0.0
