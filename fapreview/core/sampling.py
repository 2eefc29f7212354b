"""Gaussian samples: FAP values drawn near the centre of each range (docs/method.md 4).

Each sample has its own integer seed, derived from the request's seed and the sample's place, and
recorded with it, so that one sample can be redrawn alone, on any machine, from its seed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from .errors import RuleError, brief
from .numbers import real_in, whole_in
from .profile import Profile, round_half_away

DEFAULT_SIGMA_DIVISOR = 6.0
MAX_DRAWS = 10_000
#: The largest seed: one that a 64-bit integer column of any database holds.
MAX_SEED = 2**63 - 1


def sample_seed(seed: int, candidate: int, sample: int) -> int:
    """The seed of sample ``sample`` of candidate ``candidate`` under request seed ``seed``."""
    if not whole_in(seed, 0, MAX_SEED):
        raise RuleError(f"the seed must be a whole number from 0 to 2^63 - 1, got {brief(seed)}")
    return int(np.random.SeedSequence([seed, candidate, sample]).generate_state(1)[0])


def sample_values(
    profile: Profile | Mapping[int, tuple[int, int]],
    seed: int,
    sigma_divisor: float = DEFAULT_SIGMA_DIVISOR,
) -> Mapping[int, int]:
    """One FAP value per FAP: Normal(centre, (length / divisor)^2), redrawn until it falls inside
    [lo, hi], rounded to an integer. FAPs are drawn in ascending number, so the draw order (and so
    the values) depend only on the profile and the seed."""
    if not real_in(sigma_divisor, 0, math.inf, lo_open=True):
        raise RuleError(f"the sigma divisor must be a positive number, got {sigma_divisor!r}")
    faps = profile.faps if isinstance(profile, Profile) else profile
    rng = np.random.default_rng(seed)
    values: dict[int, int] = {}
    for fap in sorted(faps):
        lo, hi = faps[fap]
        if lo == hi:
            values[fap] = int(lo)
            continue
        c, sigma = (lo + hi) / 2.0, (hi - lo) / sigma_divisor
        for _ in range(MAX_DRAWS):
            x = float(rng.normal(c, sigma))
            if lo <= x <= hi:
                break
        else:
            raise RuleError(
                f"FAP {fap}: no draw fell inside [{lo}, {hi}] in {MAX_DRAWS} tries "
                f"(sigma divisor {sigma_divisor} is too small)"
            )
        values[fap] = min(max(round_half_away(x), lo), hi)
    return MappingProxyType(values)
