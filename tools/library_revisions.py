"""Measure which authored archetype profiles ask more than a face can do, and by how much
(``python -m tools.library_revisions``; ``--write`` stores the result for the library's recipe).

Why a tool: fapreview's authored profiles sum Greta's FAP values per action unit, and some sums ask
for what no face does (anger's AU23 turns the upper lip inside out, the jaw-drop units push the
lower lip into the chin, joy's AU6 lifts the cheek into the eye). The head would reduce those
values at every render; instead the library is corrected once, each FAP's value scaled by the
factor this tool finds, with the reason recorded in the profile's provenance
(``fapreview/core/data/revisions.json``, applied by :mod:`fapreview.core.authoring`). The
published profiles (fear-0, sadness-0) are never touched.

The measures, on fapreview's MakeHuman head (``meshes/makehuman``), in its FAP units:

* ``lip``: each lip's outer contour stays outside its inner one by at least 1.2 mm of red (a lip
  cannot turn inside out), each inner corner inside its outer one, and each outer corner moves up
  or down at most as far as it lies from the inner corner (2.8 mm) further than the inner corner
  does (the lips' corner is one place: Greta's values move the outer corner up to twice as far);
* ``chin``: the lower lip's outer contour stays above the chin boss (2.10) by at least a quarter of
  its neutral distance (the skin between bunches to a quarter of its height and no further);
  depress_chin (18) gives way first: Greta's jaw-drop units (AU26, AU27) push the chin boss up
  while they drop the lower lip, which contradict each other on the jaw-relative reading;
* ``teeth``: a lip pushed back (16, 17) stops 0.5 mm short of the teeth;
* ``brow``: the brow stays above the upper lid's margin by a fifth of its neutral distance;
* ``upper lip``: a raised upper lip's middle (2.2, 8.1) rises at least as far as the points beside it
  (FACS, Ekman, Friesen and Hager 2002, AU10: the centre of the upper lip is drawn straight up, its
  outer portions up but not as high); Greta's AU10 raises 2.6/2.7 three times as far as 2.2, an M;
* ``cheek``: the cheek point (5.3, 5.4) rises at most half its distance to the lower lid's margin
  (the skin between bunches to half its height): on this head 5.3 lies 22 mm under the lid, so
  at most 11 mm (247 ENS units); lifted that far the lid rises by about what MakeHuman's sculpted
  squint (``eye-*-slit``, CC0) raises it at full strength, 2.9 mm.

Each profile is checked at its range centres and both ends (the ranges the recipe makes from the
scaled values), and the factors are lowered until the head needs to reduce nothing there.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from fapreview.core import authoring
from fapreview.face.limits import effective_values
from fapreview.face.mesh import load_head
from fapreview.face.rig import build_rig

OUT = Path(__file__).resolve().parents[1] / "fapreview" / "core" / "data" / "revisions.json"
#: The most a cheek point may rise (metres): half its distance to the lower lid's margin.
CHEEK_SHARE = 0.5
CHIN_FAP = 18
#: The upper lip's middle FAPs and the points beside them (inner, outer contour).
UPPER_LIP = ((4, (8, 9)), (51, (55, 56)))
#: The head's limits that are measures of a face (limits.py's reasons), by measure; its other
#: limits (rows of skin that would fold) are the head's own business and are not held against a
#: profile.
RULES = {
    "its lip's outer contour would pass the inner one": "lip", "its inner lip corner would pass the outer one": "lip",
    "its outer lip corner would leave the inner one": "lip",
    "the lower lip would fold into the chin": "chin", "the lip would be pushed back through the teeth": "teeth",
    "the brow would fold into the upper lid": "brow",
}


def measure_of(why: str) -> str | None:
    """The measure a clamp's reason names (a partner's reduction names its partner's reason)."""
    if why.startswith("as FAP ") and "(" in why:
        why = why[why.index("(") + 1:why.rindex(")")]
    return RULES.get(why)


def cheek_caps(rig) -> dict[int, int]:
    """41/42 -> the highest value their cheek point may rise to (the ``cheek`` measure)."""
    from fapreview.face.regions import arc_height, contact_arc

    head = rig.head
    out = {}
    for fap, fp, side in ((41, "5.3", "left"), (42, "5.4", "right")):
        p = head.point(fp)
        arc = contact_arc(head, f"lid_margin_{side}", -1.0)
        if arc is None:
            continue
        lid = float(arc_height(head, arc, p[[0]])[0])
        out[fap] = int(CHEEK_SHARE * (lid - p[1]) / head.fapu0.unit(fap))
    return out


def settings(values: dict[int, float]) -> list[dict[int, int]]:
    ranges = authoring.ranges_from_values(values)
    return [{f: round((lo + hi) / 2) for f, (lo, hi) in ranges.items()},
            {f: lo for f, (lo, _) in ranges.items()}, {f: hi for f, (_, hi) in ranges.items()}]


def factors_for(rig, aus: dict[str, float], caps: dict[int, int]) -> tuple[dict[int, float], set[str]]:
    """Per FAP the factor its summed value must be scaled by, and the measures that asked it."""
    base = authoring.fap_values(aus)
    factor = {f: 1.0 for f in base}
    used: set[str] = set()
    for _ in range(60):
        need: dict[int, float] = {}  # per FAP the least ratio any setting asks of it this round

        def ask(fap: int, ratio: float, measure: str, need: dict[int, float] = need) -> None:
            need[fap] = min(need.get(fap, 1.0), max(0.0, ratio))
            used.add(measure)

        for vals in settings({f: v * factor[f] for f, v in base.items()}):
            for middle, pair in UPPER_LIP:
                for f in pair:
                    if vals.get(middle, 0) < 0 and vals.get(f, 0) < vals[middle]:
                        ask(f, vals[middle] / vals[f], "upper lip")
            for fap, cap in caps.items():
                if vals.get(fap, 0) > cap:
                    ask(fap, cap / vals[fap], "cheek")
            _, clamps = effective_values(rig, vals, frozenset(RULES))
            chin = [c for c in clamps if measure_of(c.why) == "chin"]
            if chin and factor.get(CHIN_FAP, 0.0) > 0.0 and vals.get(CHIN_FAP):
                # depress_chin gives way first, a step at a time
                ask(CHIN_FAP, 1.0 - 0.1 / factor[CHIN_FAP] if factor[CHIN_FAP] > 0.1 else 0.0, "chin")
                continue
            for c in clamps:
                ask(c.fap, 1.0 - 0.5 * (1.0 - c.shown / c.asked), measure_of(c.why) or c.why)
        if not need:
            break
        for fap, ratio in need.items():
            factor[fap] *= ratio
    return {f: round(k, 3) for f, k in factor.items() if k < 0.999}, used


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help=f"store the factors in {OUT}")
    args = ap.parse_args(argv)
    rig = build_rig(load_head())
    caps = cheek_caps(rig)
    revisions = {}
    for archetype, index, aus, _, _ in authoring.RECIPES:
        factors, used = factors_for(rig, aus, caps)
        name = f"{archetype}-{index}"
        print(f"{name}: " + (", ".join(f"{f}x{k:g}" for f, k in sorted(factors.items())) or "as summed")
              + (f"  ({', '.join(sorted(used))})" if used else ""))
        if factors:
            revisions[name] = {"scale": {str(f): k for f, k in sorted(factors.items())},
                               "measures": sorted(used)}
    if args.write:
        doc = {"format": "fapreview-library-revisions", "version": 1,
               "about": "per authored profile, the factor each summed FAP value is scaled by so that a "
                        "face can show it; measured by tools/library_revisions.py on fapreview's MakeHuman "
                        "head (its docstring names the measures)",
               "measures": authoring.REVISION_MEASURES,
               "revisions": revisions}
        OUT.write_text(json.dumps(doc, indent=1) + "\n", "utf-8")
        print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
