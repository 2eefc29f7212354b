"""FACS action units from FAP values: Greta's AU -> FAP library read in reverse.

Greta's library (``data/greta_aus.json``: isir/greta ``aulibrary.xml``) gives, for each action unit
at full intensity, the FAP values that show it. Read in reverse, an expression's FAP values are
explained by the intensities in [0, 1] of those action units whose summed FAP values come nearest
to them. Plain least squares has many best fits here (Greta's upper-lid values of AU5 are also
0.73 AU5 + 0.10 AU7 + 0.31 (AU63 + AU64)), so the fit is a relaxed non-negative lasso: a bounded
least-squares fit with a small cost per unit of intensity (:data:`PENALTY`) chooses the fewest,
weakest action units that explain the values, and a plain bounded least-squares fit of those
alone (``scipy.optimize.lsq_linear``, bounded-variable method) gives their intensities without
the penalty's shrinkage. Choices fapreview makes, none of them published figures:

* each FAP's difference is measured in units of its practical range (the FAP table's larger
  bound), so a head turn of 60000 does not outweigh a lip movement of 200;
* an action unit that moves the sides of the face (a FAP of the face's left or right, such as 12,
  raise_l_cornerlip) is fitted per side, the FAPs of the midline (4, 5, 51, 52...) shared half
  and half, so that an asymmetric expression gives L and R intensities; its intensity is the mean
  of the two; an action unit of midline FAPs only (head turns, AU29) has one intensity;
* Greta's full intensity is 1.0 (FACS intensity E), and 0..1 is cut into fifths for the letters
  A-E (A up to 0.2 ... E above 0.8); an intensity below 0.05 is absent. FACS defines its letters by
  appearance, in unequal steps, not by displacement: the letters are a reading aid, the number is
  the result;
* AU57 and AU58 (head forward, back) are left out of the fit: Greta gives them the FAPs of AU54
  and AU53 (a head pitch), so no fit could tell them apart.

What the fit cannot explain is said: the FAPs that no action unit of the library moves (the
pupils, the ears, FAP 47 ...) and the FAPs whose fitted value leaves more than half of the value.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .authoring import au_table
from .faps import FAPS
from .values import FapValues, as_dict

#: Intensity below which an action unit is absent (a fapreview choice).
PRESENT = 0.05
#: The intensity letters, each for a fifth of 0..1 (a fapreview reading of FACS's A-E).
LETTERS = "ABCDE"
#: Left out of the fit, and why.
LEFT_OUT: Mapping[str, str] = {
    "AU57": "Greta's AU57 (head forward) moves the same FAP as AU54 (head pitch 36000)",
    "AU58": "Greta's AU58 (head back) moves the same FAP as AU53 (head pitch -25090)",
}
#: FACS names of the action units in Greta's library (Ekman, Friesen and Hager, FACS manual 2002).
AU_NAMES: Mapping[str, str] = {
    "AU1": "inner brow raiser", "AU2": "outer brow raiser", "AU4": "brow lowerer",
    "AU5": "upper lid raiser", "AU6": "cheek raiser", "AU7": "lid tightener",
    "AU10": "upper lip raiser", "AU12": "lip corner puller", "AU14": "dimpler",
    "AU15": "lip corner depressor", "AU16": "lower lip depressor", "AU17": "chin raiser",
    "AU18": "lip pucker", "AU20": "lip stretcher", "AU22": "lip funneler", "AU23": "lip tightener",
    "AU24": "lip pressor", "AU25": "lips part", "AU26": "jaw drop", "AU27": "mouth stretch",
    "AU29": "jaw thrust", "AU30": "jaw sideways", "AU32": "lip bite", "AU34": "puff",
    "AU35": "cheek suck", "AU38": "nostril dilator", "AU39": "nostril compressor",
    "AU43": "eyes closed", "AU51": "head turn left", "AU52": "head turn right",
    "AU53": "head up", "AU54": "head down", "AU55": "head tilt left", "AU56": "head tilt right",
    "AU57": "head forward", "AU58": "head back", "AU61": "eyes turn left",
    "AU62": "eyes turn right", "AU63": "eyes up", "AU64": "eyes down",
}
#: How a share of the fit is said: more than this share of a FAP's value left unexplained.
POORLY = 0.5
#: The lasso's cost per unit of intensity, in squared practical ranges (a fapreview choice: the
#: smallest of 1e-4, 1e-3, 1e-2 that gave the archetype library's recipes back; 1e-2 dropped
#: sadness-0's brow lowerer) and the ridge that lets a least-squares solver carry it (elastic net
#: ``RIDGE**2 |x|^2``, negligible).
PENALTY, RIDGE = 1e-3, 1e-3


def fap_side(fap: int) -> str | None:
    """The side of the face a FAP moves ("left", "right"; the face's own) or None for the
    midline, from its standard name (``raise_l_cornerlip``, ``lower_t_lip_rm``)."""
    tokens = FAPS[fap].name.split("_")
    if "l" in tokens or "lm" in tokens:
        return "left"
    if "r" in tokens or "rm" in tokens:
        return "right"
    return None


def letter(intensity: float) -> str | None:
    """FACS's letter for an intensity in [0, 1] (None: absent)."""
    if intensity < PRESENT:
        return None
    return LETTERS[min(4, max(0, int(np.ceil(intensity * 5 - 1e-9)) - 1))]


@dataclass(frozen=True)
class Column:
    """One unknown of the fit: an action unit, on one side of the face or on both."""

    au: str
    side: str | None  # "left", "right", or None (the whole action unit)
    faps: Mapping[int, float]


@dataclass(frozen=True)
class AuFit:
    """Action-unit intensities (0..1, the mean of the sides), the sides of the lateral ones, the
    FAP values the fit gives back, and what it leaves unexplained."""

    intensities: Mapping[str, float]
    sides: Mapping[str, tuple[float, float]]
    fitted: Mapping[int, float]
    residual: Mapping[int, float]
    #: FAP -> why the fit does not explain it
    unexplained: Mapping[int, str]

    def side(self, au: str, side: str | None) -> float:
        """An action unit's intensity on one side (its only intensity if it has no sides)."""
        if side is None or au not in self.sides:
            return self.intensities.get(au, 0.0)
        return self.sides[au][0 if side == "left" else 1]


@functools.lru_cache(maxsize=1)
def columns() -> tuple[Column, ...]:
    """The fit's unknowns: every action unit of Greta's library but those left out, per side when
    it moves a side of the face (midline FAPs shared half and half)."""
    out: list[Column] = []
    for au, faps in au_table().items():
        if au in LEFT_OUT:
            continue
        sides = {fap_side(f) for f in faps}
        if sides == {None}:
            out.append(Column(au, None, {f: float(v) for f, v in faps.items()}))
            continue
        for side in ("left", "right"):
            out.append(Column(au, side, {f: (v / 2 if fap_side(f) is None else float(v))
                                         for f, v in faps.items() if fap_side(f) in (side, None)}))
    return tuple(out)


def fap_scale(fap: int) -> float:
    """What one unit of a FAP's difference is in the fit: its practical range's larger bound."""
    rng = FAPS[fap].practical_range
    return float(max(abs(rng[0]), abs(rng[1]))) if rng else 1.0


def fitted_faps() -> tuple[int, ...]:
    """The FAPs the fit weighs: those some action unit of the library moves."""
    return _matrix()[0]


@functools.lru_cache(maxsize=1)
def _matrix() -> tuple[tuple[int, ...], np.ndarray]:
    cols = columns()
    rows = tuple(sorted({f for c in cols for f in c.faps}))
    a = np.zeros((len(rows), len(cols)))
    for j, c in enumerate(cols):
        for f, v in c.faps.items():
            a[rows.index(f), j] = v / fap_scale(f)
    return rows, a


def fit_action_units(values: FapValues) -> AuFit:
    """The action units that explain ``values`` best (see the module's docstring)."""
    from scipy.optimize import lsq_linear

    vals = {f: v for f, v in as_dict(values).items() if v}
    rows, a = _matrix()
    cols = columns()
    b = np.array([vals.get(f, 0) / fap_scale(f) for f in rows])
    x = np.zeros(len(cols))
    if b.any():
        # |Ax - b|^2 + PENALTY sum(x) + RIDGE^2 |x|^2 as one least-squares problem
        n = len(cols)
        chosen = lsq_linear(np.vstack([a, RIDGE * np.eye(n)]), np.r_[b, np.full(n, -PENALTY / (2 * RIDGE))],
                            bounds=(0.0, 1.0), method="bvls").x > 1e-6
        if chosen.any():
            x[chosen] = np.clip(lsq_linear(a[:, chosen], b, bounds=(0.0, 1.0), method="bvls").x, 0.0, 1.0)
    x[x < 1e-9] = 0.0
    fitted_scaled = a @ x
    fitted = {f: float(fitted_scaled[i] * fap_scale(f)) for i, f in enumerate(rows)}
    intensities: dict[str, float] = {}
    sides: dict[str, tuple[float, float]] = {}
    for au in dict.fromkeys(c.au for c in cols):
        parts = {c.side: float(x[j]) for j, c in enumerate(cols) if c.au == au}
        if None in parts:
            intensities[au] = parts[None]
        else:
            sides[au] = (parts["left"], parts["right"])
            intensities[au] = (parts["left"] + parts["right"]) / 2
    residual = {f: vals.get(f, 0) - fitted.get(f, 0.0) for f in sorted(set(vals) | set(fitted))
                if abs(vals.get(f, 0) - fitted.get(f, 0.0)) > 1e-6}
    unexplained: dict[int, str] = {}
    for f, v in sorted(vals.items()):
        if f not in rows:
            unexplained[f] = "no action unit of Greta's library moves it"
        elif abs(residual.get(f, 0.0)) > POORLY * abs(v):
            unexplained[f] = (f"the action units explain {fitted.get(f, 0.0):.0f} of its {v}")
    return AuFit(intensities, sides, fitted, residual, unexplained)
