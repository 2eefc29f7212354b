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
                     note: str) -> Profile:
    values = fap_values(aus)
    return Profile.create(
        f"{archetype}-{index}",
        ranges_from_values(values),
        archetype,
        index,
        {
            "kind": "authored",
            "source": "authored by fapreview from public facts; not a published profile",
            "action_units": dict(aus),
            "combination": combination,
            "au_to_fap": "Greta aulibrary.xml (isir/greta 48345c53), via mpeg4.md 1.2",
            "values": {str(k): round(v, 3) for k, v in sorted(values.items())},
            "ranges": f"v +/- max({SPREAD} |v|, {MIN_HALF_WIDTH}), FAPs with |v| < {MIN_VALUE} "
                      "left out, unidirectional FAPs clipped at 0",
            "note": note,
        },
    )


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
