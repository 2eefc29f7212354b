"""The project's depressed candidate beside the paper's Table 2, bound by bound.

Table 2's FAP set and signs follow from the rules, its numbers follow from no reading of them
(docs/method.md 3.4). This module reports the comparison rather than bending the defaults to fit it.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from .faps import FAPS
from .generate import ACTIVATIONS, ANGLES, WEIGHTS, Options, Request, generate
from .lexicon import Lexicon
from .library import Library
from .ruleset import RuleSet

#: The paper's depressed row (Table 2). The printed rows hold the bounds in either order (F19-F22
#: print the upper bound first); they are stored here as [lo, hi].
DEPRESSED: dict[int, tuple[int, int]] = {
    3: (160, 230), 5: (-100, -65), 19: (-310, -110), 20: (-315, -120), 21: (-310, -110),
    22: (-315, -120), 31: (61, 167), 32: (57, 160), 33: (65, 100), 34: (65, 100),
    35: (25, 60), 36: (25, 60),
}


@dataclass(frozen=True)
class Comparison:
    label: str
    options: Options
    ours: dict[int, tuple[int, int]]
    mean_abs_diff: float
    missing: tuple[int, ...]
    extra: tuple[int, ...]


def compare_table2(lexicon: Lexicon, library: Library, options: Options, label: str) -> Comparison:
    """Depressed from fear P^(0) and sadness P^(0) under ``options``, against Table 2."""
    result = generate(Request(term="depressed", pair=("fear", "sadness"), options=options),
                      lexicon, library)
    first = next(c for c in result.candidates if c.profiles == (0, 0))
    ours = dict(first.faps)
    diffs = [abs(ours[f][i] - DEPRESSED[f][i]) for f in DEPRESSED if f in ours for i in (0, 1)]
    missing = tuple(f for f in DEPRESSED if f not in ours)
    extra = tuple(f for f in ours if f not in DEPRESSED)
    mad = sum(diffs) / len(diffs) if diffs else float("nan")
    return Comparison(label, options, ours, mad, missing, extra)


def fixed_readings(lexicon: Lexicon, library: Library) -> list[Comparison]:
    """Every reading of the printed rules the options give (each weighting, activation scale,
    angle form, and rule 2's length factor 1 or the garbled 1/3), against Table 2."""
    out = []
    for weights, activation, angle, factor in itertools.product(WEIGHTS, ACTIVATIONS, ANGLES,
                                                                (1.0, 1 / 3)):
        options = Options(weights=weights, activation=activation, angle=angle,  # type: ignore[arg-type]
                          length_factor=factor, samples=0)
        out.append(compare_table2(lexicon, library, options, "fixed"))
    return out


def table2_report(lexicon: Lexicon, library: Library, rule_set: RuleSet | None = None
                  ) -> tuple[str, list[Comparison]]:
    """Table 2 beside the default and literal readings (and ``rule_set``'s, when given: a set
    fitted to what a panel approved), bound by bound, with each one's mean absolute difference
    and, for a set, the best of the fixed readings to beat."""
    comps = [compare_table2(lexicon, library, Options(samples=0), "default"),
             compare_table2(lexicon, library, Options.literal(samples=0), "literal")]
    if rule_set is not None:
        comps.append(compare_table2(lexicon, library, Options(rules=rule_set, samples=0),
                                    rule_set.name[:13]))
    head = f"{'FAP':>4} {'name':<18} {'Table 2':>13}"
    for c in comps:
        head += f" {c.label:>13} {'diff':>9}"
    lines = ["Depressed (-0.3, -2.5) from fear P(0) and sadness P(0): the paper's Table 2 beside "
             "fapreview", head]
    for fap in sorted(set(DEPRESSED) | {f for c in comps for f in c.ours}):
        paper = DEPRESSED.get(fap)
        row = f"{fap:>4} {FAPS[fap].name:<18} {_fmt(paper):>13}"
        for c in comps:
            ours = c.ours.get(fap)
            diff = "" if ours is None or paper is None else \
                f"{ours[0] - paper[0]:+d},{ours[1] - paper[1]:+d}"
            row += f" {_fmt(ours):>13} {diff:>9}"
        lines.append(row)
    for c in comps:
        lines.append(f"{c.label}: {_reading(c, rule_set)}: mean absolute difference per bound "
                     f"{c.mean_abs_diff:.1f} FAP units; Table 2 FAPs missing: "
                     f"{', '.join(map(str, c.missing)) or 'none'}; extra: "
                     f"{', '.join(map(str, c.extra)) or 'none'}")
    if rule_set is not None:
        readings = fixed_readings(lexicon, library)
        best = min(readings, key=lambda c: c.mean_abs_diff)
        lines.append(f"the best of the {len(readings)} fixed readings of the printed rules: "
                     f"{_reading(best, None)}, {best.mean_abs_diff:.1f} FAP units per bound; "
                     f"rule set {rule_set.name}: {comps[-1].mean_abs_diff:.1f}")
    lines.append("docs/method.md 3.4: no fixed reading of the printed rules reproduces Table "
                 "2's numbers; the paper's final profiles are the ones experts approved.")
    return "\n".join(lines), comps


def _reading(c: Comparison, rule_set: RuleSet | None) -> str:
    if rule_set is not None and c.options.rules is not None:
        return f"rule set {rule_set.label}"
    o = c.options
    return (f"weights={o.weights} activation={o.activation} angle={o.angle} length factor="
            f"{o.length_factor:.3g}")


def _fmt(rng: tuple[int, int] | None) -> str:
    return "-" if rng is None else f"[{rng[0]}, {rng[1]}]"
