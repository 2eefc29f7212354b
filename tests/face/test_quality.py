"""The mesh check (``fapreview/face/quality.py``, ``checkrun.py``, ``fapreview mesh check``):
it passes on every archetype, lexicon word and FAP alone, finds each kind of fault where one is,
keeps the head's stored limits current, and renders and sheets say what the head drew otherwise."""

from __future__ import annotations


import numpy as np
import pytest

from fapreview.cli.main import main
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
from fapreview.face.checkrun import background_holes, measure_limits, run_check
from fapreview.face.limits import measured_limits
from fapreview.face.pose import deform
from fapreview.face.quality import check_pose, check_values, safe_pose


@pytest.mark.render
def test_the_mesh_check_passes_on_every_case(rig, service):
    """(How long it takes: tools/bench_face.py, "the mesh check".)"""
    report = run_check(rig, load_library(), load_lexicon(), service)
    assert report.cases > 500 and report.renders > 70
    assert report.ok, report.failed
    assert report.faults == {}  # the lexicon's candidates and each FAP alone too


@pytest.mark.parametrize("values,kind", [
    ({31: -900}, "flipped triangles"),
    ({3: 1080}, "stretched edges"),
    ({27: 600}, "eyeball out of its socket"),
    ({23: 153600}, "iris outside the eye opening"),
    ({3: 500, 15: 1080}, "teeth outside the face"),
])
def test_each_kind_of_fault_is_found_where_the_head_is_pushed_past_it(rig, values, kind):
    found = check_values(rig, values, limit=False)  # drawn as asked
    assert kind in {f.kind for f in found}, found
    assert check_pose(rig, safe_pose(rig, values)[0]) == ()  # as the renderer draws it: whole


def test_crossing_lips_and_lids_are_found(rig, head):
    pose = deform(rig, {}, warn=False)
    for name, kind in (("lips", "lips crossing"), ("lids_left", "lids crossing"),
                       ("vermilion_lower", "lip rolled inside out")):
        guard = next(g for g in rig.order_guards if g.name == name)
        skin = pose.skin.copy()
        skin[guard.lower, 1] = skin[guard.upper, 1] + 0.001  # the lower arc 1 mm over the upper
        from dataclasses import replace

        found = check_pose(rig, replace(pose, skin=skin))
        assert kind in {f.kind for f in found}, name


def test_background_through_the_face_is_counted_only_where_enclosed():
    from fapreview.face.render import BACKGROUND

    bg = np.round(np.asarray(BACKGROUND) * 255).astype(np.uint8)
    img = np.tile(bg, (40, 40, 1))
    img[10:30, 10:30] = (150, 110, 90)  # a face
    assert background_holes(img) == 0
    img[18:21, 18:22] = bg  # a tear
    assert background_holes(img) == 12


def test_the_stored_limits_are_what_the_check_measures(rig, head):
    assert measure_limits(rig) == dict(measured_limits(head))


def test_mesh_check_command(capsys):
    assert main(["mesh", "check", "--no-render"]) == 0
    out = capsys.readouterr().out
    assert "archetypes: no fault within their ranges" in out
    assert "FAP 41 lift_l_cheek" in out and "shows -" in out


def test_mesh_check_fails_on_a_fault_in_an_archetype(tmp_path, capsys):
    """A profile whose FAPs, each within what the head shows alone, fold the face together (every
    FAP at its practical maximum) fails the check (exit 1) and is named."""
    import json

    from fapreview.core.faps import FAPS

    doc = load_library().to_dict()
    faps = {str(f): [i.practical_range[1] - 1, i.practical_range[1]] for f, i in FAPS.items()
            if i.practical_range and i.practical_range[1] > 0 and f not in (1, 2)}
    doc["profiles"].append({"id": "extreme-0", "archetype": "extreme", "index": 0, "faps": faps,
                            "provenance": {"source": "a test profile past what the head shows"}})
    lib = tmp_path / "lib.json"
    lib.write_text(json.dumps(doc))
    assert main(["mesh", "check", "--no-render", "--library", str(lib)]) == 1
    out = capsys.readouterr().out
    assert "FAIL extreme-0 centres" in out and "archetypes: 3 cases with a fault" in out


@pytest.mark.render
def test_renders_say_what_the_head_drew_otherwise(service):
    from fapreview.face.render import RenderRequest

    res = service.render(RenderRequest.of({41: 600, 42: 600, 27: 300, 3: 500}, size=64))
    text = " ".join(res.warnings)
    for fap in (41, 42, 27):
        assert f"FAP {fap} (" in text and "drawn as" in text, fap
    assert "FAP 3 (" not in text  # open_jaw 500 is within what the head shows
    assert res.drawn[3] == 500 and res.drawn[41] < 600 and res.drawn[27] < 300
