"""FACS action units from FAP values (Greta's library read in reverse), by hand for profiles whose
recipe is known, and the files of the export."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fapreview.core.authoring import RECIPES, au_table, fap_values
from fapreview.core.engine_files import FACS_COLUMNS
from fapreview.core.expressions import centres
from fapreview.core.facs import fap_scale, fap_side, fit_action_units, fitted_faps, letter

#: The FAPs the fit weighs (those some action unit moves).
FAPS_FITTED = set(fitted_faps())


def _profile(library, name):
    return centres(next(p for a in library for p in library[a] if p.name == name).faps)


def _present(fit):
    return {au: round(v, 3) for au, v in fit.intensities.items() if letter(v)}


def test_joy_0_is_au6_and_au12_at_full_intensity(library):
    fit = fit_action_units(_profile(library, "joy-0"))
    assert _present(fit) == {"AU6": 1.0, "AU12": 1.0}
    assert letter(fit.intensities["AU6"]) == letter(fit.intensities["AU12"]) == "E"
    assert fit.sides["AU12"] == pytest.approx((1.0, 1.0)) and fit.unexplained == {}


def test_surprise_0_is_the_brow_raisers_the_lid_raiser_and_the_jaw_drop(library):
    # surprise-0 = AU1 + AU2 + AU5 + AU26 (authoring.py); plain least squares would also take
    # 0.73 AU5 + 0.10 AU7 + 0.31 (AU63 + AU64) for the lids: the lasso takes the fewest
    fit = fit_action_units(_profile(library, "surprise-0"))
    assert _present(fit) == pytest.approx({"AU1": 1.0, "AU2": 1.0, "AU5": 1.0, "AU26": 1.0}, abs=2e-3)


@pytest.mark.parametrize("archetype, index, aus, source, note", RECIPES)
def test_each_authored_archetype_gives_its_recipe_back(library, archetype, index, aus, source, note):
    """The library's authored profiles are Greta's action units summed (authoring.py): the fit
    finds each of them at its intensity (AU9 excepted: Greta's library has none)."""
    fit = fit_action_units(_profile(library, f"{archetype}-{index}"))
    for au, intensity in aus.items():
        assert fit.intensities[au] == pytest.approx(intensity, abs=0.03), au


def test_intensities_and_letters_by_hand():
    half = {f: round(v) for f, v in fap_values({"AU12": 0.5}).items()}
    fit = fit_action_units(half)
    assert _present(fit) == pytest.approx({"AU12": 0.5}, abs=0.01) and letter(0.5) == "C"
    assert [letter(x) for x in (0.04, 0.05, 0.2, 0.21, 0.4, 0.6, 0.61, 0.8, 0.81, 1.0)] == [
        None, "A", "A", "B", "B", "C", "D", "D", "E", "E"]


def test_an_asymmetric_smile_is_au12_on_the_left():
    left = {f: round(v if fap_side(f) == "left" else v / 2) for f, v in au_table()["AU12"].items()
            if fap_side(f) != "right"}
    fit = fit_action_units(left)
    assert fit.sides["AU12"] == pytest.approx((1.0, 0.0), abs=0.01)
    assert fit.intensities["AU12"] == pytest.approx(0.5, abs=0.01)


def test_what_no_action_unit_explains_is_listed():
    fit = fit_action_units({65: 300, 29: 100, 31: 370, 32: 370})
    assert fit.unexplained[65] == fit.unexplained[29] == "no action unit of Greta's library moves it"
    assert 31 not in fit.unexplained  # AU1's and AU2's brows explain it
    assert fit_action_units({}).intensities == dict.fromkeys(fit.intensities, 0.0)


def test_the_export_writes_the_action_units_as_json_and_csv(exported):
    doc = json.loads((exported / "facs.json").read_text())
    by_name = {e["name"]: e for e in doc["expressions"]}
    assert {a["au"]: a["letter"] for a in by_name["joy-0"]["action_units"]} == {"AU6": "E", "AU12": "E"}
    assert "Greta" in doc["method"]["library"] and by_name["joy-0/sample1"]["of"] == "joy-0"
    with (exported / "facs.csv").open(newline="") as fh:
        reader = csv.DictReader(fh)
        assert tuple(reader.fieldnames or ()) == FACS_COLUMNS
        rows = list(reader)
    joy = {r["au"]: r for r in rows if r["expression"] == "joy-0"}
    assert set(joy) == {"AU6", "AU12"} and joy["AU12"]["name"] == "lip corner puller"
    assert float(joy["AU12"]["intensity"]) == pytest.approx(1.0) and joy["AU12"]["left"] == "1.0"
    assert {r["expression"] for r in rows} == set(by_name)


@given(st.dictionaries(st.sampled_from(sorted(au_table())), st.floats(0.0, 1.5), max_size=4))
def test_the_fit_is_bounded_and_never_worse_than_no_action_unit(aus):
    values = {f: round(v) for f, v in fap_values(aus).items() if round(v)}
    fit = fit_action_units(values)
    assert all(0.0 <= v <= 1.0 for v in fit.intensities.values())
    for au, (left, right) in fit.sides.items():
        assert fit.intensities[au] == pytest.approx((left + right) / 2)
    # in the fit's own units (each FAP over its practical range), the neutral face is a candidate
    # answer: the fit is never further from the values than it
    def norm(d):
        return float(np.linalg.norm([v / fap_scale(f) for f, v in d.items() if f in FAPS_FITTED])) if d else 0.0
    assert norm(fit.residual) <= norm(values) + 1e-9
