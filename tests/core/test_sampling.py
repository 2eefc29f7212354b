"""Gaussian samples: near the centre, seeded, and the same on every machine."""

import statistics

import pytest

from fapreview.core.errors import RuleError
from fapreview.core.generate import Options, Request, generate
from fapreview.core.profile import Profile
from fapreview.core.sampling import sample_seed, sample_values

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
