"""How fapreview authored the archetype profiles that the paper does not print.

The paper's reference [7] holds the full tables, but they could not be found, so
joy, anger, disgust and surprise, and second profiles of fear and sadness, are built here from
public facts: Greta's FAP values per action unit and its (or Ekman and Friesen's) action-unit
combinations. The numbers are derived by code, not typed in, so that the packaged library can be
checked against its recipe (``tests/core/test_library.py``) and rebuilt with
``python -m fapreview.core.authoring``.

Range rule (a fapreview choice, not a published one): each FAP's value v, summed over the action
units at their intensities, becomes [v - h, v + h] with h = max(SPREAD * |v|, MIN_HALF_WIDTH),
rounded half away from zero and clipped at 0 for unidirectional FAPs; FAPs with |v| < MIN_VALUE
are left out as too small to see.

Revisions: where a sum asks more than a face can do (a lip turned inside out, the lower lip pushed
into the chin, the cheek lifted into the eye), the summed values are scaled before the ranges are
made, by the factors in ``data/revisions.json`` (measured by ``tools/library_revisions.py`` on
fapreview's head, the measures in :data:`REVISION_MEASURES`); the profile's provenance records the
factors, the measures and the values as summed. The published profiles are never revised.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Mapping
from importlib import resources
from typing import Any

from .datafile import dumps
from .faps import UNIDIRECTIONAL
from .profile import Profile, round_half_away

SPREAD = 0.25
MIN_HALF_WIDTH = 20
MIN_VALUE = 15

GRETA = "Greta facelibrary.xml (isir/greta 48345c53)"
EKMAN = "Ekman and Friesen's EMFACS prototype (docs/method.md 6)"
MPEG4 = "the MPEG-4 standard's description of the expression (mpeg4.md 1.1)"

#: (archetype, index, action units with intensities, where the combination comes from, note)
RECIPES: tuple[tuple[str, int, dict[str, float], str, str], ...] = (
    ("joy", 0, {"AU6": 1.0, "AU12": 1.0}, GRETA, "cheek raiser and lip-corner puller (= Ekman 6+12)"),
    ("joy", 1, {"AU6": 1.0, "AU12": 1.0, "AU25": 1.0, "AU26": 0.5}, MPEG4,
     "'mouth open, mouth corners pulled back toward the ears': Ekman 6+12 with lips parted (AU25) "
     "and the jaw half dropped (AU26 at 0.5, an authored intensity)"),
    ("sadness", 1, {"AU1": 1.0, "AU4": 1.0, "AU15": 1.0}, GRETA, "= Ekman 1+4+15"),
    ("anger", 0, {"AU4": 0.8, "AU5": 0.3, "AU7": 0.3, "AU23": 1.0}, GRETA, "Greta's intensities"),
    ("anger", 1, {"AU4": 1.0, "AU5": 1.0, "AU7": 1.0, "AU23": 1.0}, EKMAN, "4+5+7+23 at full intensity"),
    ("fear", 1, {"AU1": 1.0, "AU2": 1.0, "AU4": 1.0, "AU5": 1.0, "AU20": 0.3, "AU26": 1.0}, GRETA,
     "Greta's intensities; Ekman's AU7 is absent from Greta's fear"),
    ("disgust", 0, {"AU6": 0.6, "AU15": 1.0, "AU16": 1.0}, GRETA,
     "Greta's disgust also names AU9 (0.6), but its AU library has no AU9, so it is left out"),
    ("disgust", 1, {"AU10": 1.0, "AU15": 1.0, "AU16": 1.0}, EKMAN,
     "Ekman's 10+15+16 variant (upper-lip raiser in place of the nose wrinkler AU9)"),
    ("surprise", 0, {"AU1": 1.0, "AU2": 1.0, "AU5": 1.0, "AU26": 1.0}, GRETA, "= Ekman 1+2+5+26"),
    ("surprise", 1, {"AU1": 1.0, "AU2": 1.0, "AU5": 1.0, "AU27": 1.0}, MPEG4,
     "'eyebrows raised, upper eyelids wide open, jaw opened': the wide mouth stretch AU27 in "
     "place of AU26"),
)

#: The two profiles the paper prints (Table 2), columns with zero values omitted as there.
#: Depressed's row is in :mod:`fapreview.core.reproduce`.
TABLE2_SOURCE = "Raouzaiou et al., Table 2 (profiles 'in the form they are stored in the system')"
TABLE2: dict[str, dict[int, tuple[int, int]]] = {
    "fear": {3: (400, 560), 5: (-240, -160), 19: (-630, -570), 20: (-630, -570),
             21: (-630, -570), 22: (-630, -570), 31: (260, 340), 32: (260, 340),
             33: (160, 240), 34: (160, 240), 35: (60, 140), 36: (60, 140)},
    "sadness": {19: (-265, -41), 20: (-270, -52), 21: (-265, -41), 22: (-270, -52),
                31: (30, 140), 32: (26, 134)},
}


#: What each measure of a revision says (the numbers are fapreview's head's, in its FAP units).
REVISION_MEASURES: dict[str, str] = {
    "lip": "each lip's outer contour stays outside its inner one by at least 1.2 mm of red (a lip cannot "
           "turn inside out), each inner lip corner inside its outer one, and each outer corner moves up or "
           "down at most as far as it lies from the inner one (2.8 mm) further than the inner corner does",
    "chin": "the lower lip's outer contour stays above the chin boss (2.10) by at least a quarter of its "
            "neutral distance; depress_chin (18), whose upward push contradicts a dropped lower lip on "
            "the jaw-relative reading of the lip FAPs, gives way first",
    "teeth": "a lip pushed back (16, 17) stops 0.5 mm short of the teeth",
    "brow": "the brow stays above the upper lid's margin by a fifth of its neutral distance",
    "upper lip": "a raised upper lip's middle (2.2, 8.1) rises at least as far as the points beside it "
                 "(FACS, Ekman, Friesen and Hager 2002, AU10: the centre of the upper lip is drawn straight up, "
                 "its outer portions up but not as high)",
    "cheek": "the cheek point (5.3, 5.4) rises at most half its distance to the lower lid's margin (the "
             "skin between bunches to half its height; the lid then rises about as far as MakeHuman's "
             "sculpted squint, eye-*-slit, raises it at full strength)",
}
REVISIONS_SOURCE = ("tools/library_revisions.py, measured on fapreview's MakeHuman head (meshes/makehuman), "
                    "factors in fapreview/core/data/revisions.json")


def revisions() -> Mapping[str, Mapping[str, Any]]:
    """Profile name -> {"scale": {FAP: factor}, "measures": [...]} for the revised profiles."""
    raw = json.loads(resources.files("fapreview.core").joinpath("data/revisions.json").read_text())
    return {name: {"scale": {int(f): float(k) for f, k in rec["scale"].items()},
                   "measures": list(rec["measures"])} for name, rec in raw["revisions"].items()}


def au_table() -> Mapping[str, Mapping[int, int]]:
    raw = json.loads(resources.files("fapreview.core").joinpath("data/greta_aus.json").read_text())
    return {au: {int(k): int(v) for k, v in faps.items()} for au, faps in raw["action_units"].items()}


def fap_values(action_units: Mapping[str, float]) -> dict[int, float]:
    """Summed FAP values of action units at their intensities."""
    table = au_table()
    values: dict[int, float] = {}
    for au, intensity in action_units.items():
        for fap, value in table[au].items():
            values[fap] = values.get(fap, 0.0) + intensity * value
    return values


def ranges_from_values(values: Mapping[int, float]) -> dict[int, tuple[int, int]]:
    out: dict[int, tuple[int, int]] = {}
    for fap, v in sorted(values.items()):
        if abs(v) < MIN_VALUE:
            continue
        h = max(SPREAD * abs(v), MIN_HALF_WIDTH)
        lo, hi = round_half_away(v - h), round_half_away(v + h)
        if fap in UNIDIRECTIONAL:
            lo, hi = max(lo, 0), max(hi, 0)
            if hi == 0:
                continue
        out[fap] = (lo, hi)
    return out


def authored_profile(archetype: str, index: int, aus: Mapping[str, float], combination: str,
                     note: str, revised: bool = True) -> Profile:
    """The library's profile of one recipe (``revised=False``: as summed, before the revision that
    keeps it within what a face can do; what an action-unit fit must give back exactly)."""
    name = f"{archetype}-{index}"
    summed = fap_values(aus)
    revision = revisions().get(name) if revised else None
    scale = revision["scale"] if revision else {}
    values = {f: v * scale.get(f, 1.0) for f, v in summed.items()}
    provenance: dict[str, Any] = {
        "kind": "authored",
        "source": "authored by fapreview from public facts; not a published profile",
        "action_units": dict(aus),
        "combination": combination,
        "au_to_fap": "Greta aulibrary.xml (isir/greta 48345c53), via mpeg4.md 1.2",
        "values": {str(k): round(v, 3) for k, v in sorted(values.items())},
        "ranges": f"v +/- max({SPREAD} |v|, {MIN_HALF_WIDTH}), FAPs with |v| < {MIN_VALUE} "
                  "left out, unidirectional FAPs clipped at 0",
        "note": note,
    }
    if revision:
        provenance["revision"] = {
            "reason": "the summed values ask more than a face can do: "
                      + "; ".join(REVISION_MEASURES[m] for m in revision["measures"]),
            "scaled": {str(f): k for f, k in sorted(scale.items())},
            "values_as_summed": {str(k): round(v, 3) for k, v in sorted(summed.items())},
            "measured_by": REVISIONS_SOURCE,
        }
    return Profile.create(name, ranges_from_values(values), archetype, index, provenance)


def published_profile(archetype: str) -> Profile:
    return Profile.create(
        f"{archetype}-0", TABLE2[archetype], archetype, 0,
        {"kind": "published", "source": TABLE2_SOURCE,
         "note": "as printed; the paper omits the columns that hold zero"},
    )


def build_library_dict() -> dict[str, Any]:
    from .library import FORMAT, profile_to_dict

    profiles = [published_profile("fear"), published_profile("sadness")]
    profiles += [authored_profile(*recipe) for recipe in RECIPES]
    profiles.sort(key=lambda p: (str(p.archetype), p.index or 0))
    return {"format": FORMAT, "version": 1,
            "about": "fapreview's archetype profiles; see fapreview/core/authoring.py",
            "profiles": [profile_to_dict(p) for p in profiles]}


def main() -> None:
    sys.stdout.write(dumps(build_library_dict()))


if __name__ == "__main__":
    main()
