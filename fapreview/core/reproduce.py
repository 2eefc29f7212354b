"""The project's depressed candidate beside the paper's Table 2, bound by bound.

Table 2's FAP set and signs follow from the rules, its numbers follow from no reading of them
(docs/method.md 3.4). This module reports the comparison rather than bending the defaults to fit it.
"""

from __future__ import annotations

from dataclasses import dataclass

from .generate import Options, Request, generate
from .lexicon import Lexicon
from .library import Library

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


def table2_report(lexicon: Lexicon, library: Library) -> tuple[str, list[Comparison]]:
    comps = [compare_table2(lexicon, library, Options(samples=0), "default"),
             compare_table2(lexicon, library, Options.literal(samples=0), "literal")]
    head = f"{'FAP':>4} {'name':<18} {'Table 2':>13}"
    for c in comps:
        head += f" {c.label:>13} {'diff':>9}"
    lines = ["Depressed (-0.3, -2.5) from fear P(0) and sadness P(0): the paper's Table 2 beside "
             "fapreview", head]
    from .faps import FAPS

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
        o = c.options
        lines.append(
            f"{c.label}: weights={o.weights} activation={o.activation} angle={o.angle} "
            f"length factor={o.length_factor:.3g}: mean absolute difference per bound "
            f"{c.mean_abs_diff:.1f} FAP units; Table 2 FAPs missing: "
            f"{', '.join(map(str, c.missing)) or 'none'}; extra: {', '.join(map(str, c.extra)) or 'none'}")
    lines.append("docs/method.md 3.4: no reading of the printed rules reproduces Table 2's numbers; "
                 "the paper's final profiles are the ones experts approved.")
    return "\n".join(lines), comps


def _fmt(rng: tuple[int, int] | None) -> str:
    return "-" if rng is None else f"[{rng[0]}, {rng[1]}]"
