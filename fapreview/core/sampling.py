"""Gaussian samples: FAP values drawn near the centre of each range (docs/method.md 4).

Each sample has its own integer seed, derived from the request's seed and the sample's place, and
recorded with it, so that one sample can be redrawn alone, on any machine, from its seed.

A left/right pair of FAPs (:data:`~fapreview.core.faps.LEFT_RIGHT`: 31/32 the inner brows, 59/60
the mouth's corners...) is one movement of a face, so by default a sample draws it once: one
z-score for both sides, each side's value at that z-score in its own range (``paired``); a pair
asked alike is then drawn alike, and a pair asked unalike keeps its proportion. ``independent``
draws each side alone, as fapreview did before the choice existed: a request stored without it
meant that, and still does (:data:`STORED_WITHOUT_CHOICE`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from .errors import RuleError, brief
from .faps import MIRROR
from .numbers import real_in, whole_in
from .profile import Profile, round_half_away

DEFAULT_SIGMA_DIVISOR = 6.0
MAX_DRAWS = 10_000
#: The largest seed: one that a 64-bit integer column of any database holds.
MAX_SEED = 2**63 - 1
#: How a sample draws a left/right pair: once for both sides (the default), or each side alone.
PAIR_DRAWS: tuple[str, ...] = ("paired", "independent")
DEFAULT_PAIR_DRAWS = "paired"
#: What a request stored before the choice existed drew: each side alone.
STORED_WITHOUT_CHOICE = "independent"


def sample_seed(seed: int, candidate: int, sample: int) -> int:
    """The seed of sample ``sample`` of candidate ``candidate`` under request seed ``seed``."""
    if not whole_in(seed, 0, MAX_SEED):
        raise RuleError(f"the seed must be a whole number from 0 to 2^63 - 1, got {brief(seed)}")
    return int(np.random.SeedSequence([seed, candidate, sample]).generate_state(1)[0])


def check_pair_draws(pair_draws: object) -> str:
    """``pair_draws`` when it is one of :data:`PAIR_DRAWS`; a RuleError otherwise."""
    if pair_draws not in PAIR_DRAWS:
        raise RuleError(f"pair draws must be one of {', '.join(PAIR_DRAWS)}, got {brief(pair_draws)}")
    return str(pair_draws)


def sample_values(
    profile: Profile | Mapping[int, tuple[int, int]],
    seed: int,
    sigma_divisor: float = DEFAULT_SIGMA_DIVISOR,
    pair_draws: str = DEFAULT_PAIR_DRAWS,
) -> Mapping[int, int]:
    """One FAP value per FAP: Normal(centre, (length / divisor)^2), redrawn until it falls inside
    [lo, hi], rounded to an integer. FAPs are drawn in ascending number, so the draw order (and so
    the values) depend only on the profile and the seed.

    ``paired``: the second FAP of a left/right pair whose first side was drawn takes no draw of
    its own but the first side's z-score, (x - centre) / sigma, in its own range: inside it, since
    both ranges hold |z| <= divisor / 2. A pair one of whose sides is a single value (lo = hi)
    gives no z-score: the other side is drawn alone. ``independent``: every FAP is drawn alone."""
    if not real_in(sigma_divisor, 0, math.inf, lo_open=True):
        raise RuleError(f"the sigma divisor must be a positive number, got {sigma_divisor!r}")
    paired = check_pair_draws(pair_draws) == "paired"
    faps = profile.faps if isinstance(profile, Profile) else profile
    rng = np.random.default_rng(seed)
    values: dict[int, int] = {}
    z_of: dict[int, float] = {}
    for fap in sorted(faps):
        lo, hi = faps[fap]
        if lo == hi:
            values[fap] = int(lo)
            continue
        c, sigma = (lo + hi) / 2.0, sigma_of((lo, hi), sigma_divisor)
        partner = MIRROR.get(fap)
        if paired and partner in z_of:
            x = c + z_of[partner] * sigma
        else:
            x = _draw(rng, fap, lo, hi, c, sigma, sigma_divisor)
            z_of[fap] = (x - c) / sigma
        values[fap] = min(max(round_half_away(x), lo), hi)
    return MappingProxyType(values)


def sigma_of(rng: tuple[float, float], sigma_divisor: float = DEFAULT_SIGMA_DIVISOR) -> float:
    """The standard deviation a sample of a range is drawn with: its length / the divisor."""
    return (rng[1] - rng[0]) / sigma_divisor


def z_score(value: float, rng: tuple[float, float],
            sigma_divisor: float = DEFAULT_SIGMA_DIVISOR) -> float:
    """A value's place in a range's distribution, (value - centre) / sigma (0 for a range of one
    value, which has no spread)."""
    sigma = sigma_of(rng, sigma_divisor)
    return 0.0 if sigma <= 0 else (value - (rng[0] + rng[1]) / 2.0) / sigma


def value_at(z: float, rng: tuple[int, int], sigma_divisor: float = DEFAULT_SIGMA_DIVISOR) -> int:
    """The value at z-score ``z`` of a range (centre + z x sigma), rounded and kept inside it as
    a sample's value is: the correction editor keeps a sample's place when its range moves."""
    lo, hi = rng
    x = (lo + hi) / 2.0 + z * sigma_of(rng, sigma_divisor)
    return int(min(max(round_half_away(x), lo), hi))


def _draw(rng: np.random.Generator, fap: int, lo: int, hi: int, c: float, sigma: float,
          sigma_divisor: float) -> float:
    """One draw of Normal(c, sigma^2) inside [lo, hi]."""
    for _ in range(MAX_DRAWS):
        x = float(rng.normal(c, sigma))
        if lo <= x <= hi:
            return x
    raise RuleError(
        f"FAP {fap}: no draw fell inside [{lo}, {hi}] in {MAX_DRAWS} tries "
        f"(sigma divisor {sigma_divisor} is too small)"
    )
