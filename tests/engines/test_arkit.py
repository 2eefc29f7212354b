"""ARKit blendshapes from FAP values, computed by hand from the table's rows; the Live Link Face CSV
read with the columns the app records."""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fapreview.core.animation import Timing
from fapreview.core.arkit import arkit_map, arkit_weights, rotation_columns, timecode
from fapreview.core.authoring import au_table
from fapreview.core.expressions import centres
from fapreview.core.facs import fap_side

#: The columns a Live Link Face recording has, in its order, typed from one
#: (alexdjulin/LiveLinkFace-CSV-Retarget-For-Motionbuilder, anim/S07-001.csv).
LIVE_LINK_FACE = (
    "Timecode BlendShapeCount EyeBlinkLeft EyeLookDownLeft EyeLookInLeft EyeLookOutLeft EyeLookUpLeft "
    "EyeSquintLeft EyeWideLeft EyeBlinkRight EyeLookDownRight EyeLookInRight EyeLookOutRight EyeLookUpRight "
    "EyeSquintRight EyeWideRight JawForward JawRight JawLeft JawOpen MouthClose MouthFunnel MouthPucker "
    "MouthRight MouthLeft MouthSmileLeft MouthSmileRight MouthFrownLeft MouthFrownRight MouthDimpleLeft "
    "MouthDimpleRight MouthStretchLeft MouthStretchRight MouthRollLower MouthRollUpper MouthShrugLower "
    "MouthShrugUpper MouthPressLeft MouthPressRight MouthLowerDownLeft MouthLowerDownRight MouthUpperUpLeft "
    "MouthUpperUpRight BrowDownLeft BrowDownRight BrowInnerUp BrowOuterUpLeft BrowOuterUpRight CheekPuff "
    "CheekSquintLeft CheekSquintRight NoseSneerLeft NoseSneerRight TongueOut HeadYaw HeadPitch HeadRoll "
    "LeftEyeYaw LeftEyePitch LeftEyeRoll RightEyeYaw RightEyePitch RightEyeRoll").split()
DOCS = Path(__file__).resolve().parents[2] / "docs" / "engines.md"


def _profile(library, name):
    return centres(next(p for a in library for p in library[a] if p.name == name).faps)


def _on(weights, tol=1e-3):
    return {k: round(v, 3) for k, v in weights.items() if v > tol}


def test_joy_0_is_the_cheek_raiser_and_the_lip_corner_puller(library):
    # joy-0 is Greta's AU6 + AU12 at full intensity (authoring.py): both sides of both, nothing else
    assert _on(arkit_weights(_profile(library, "joy-0"))) == {
        "mouthSmileLeft": 1.0, "mouthSmileRight": 1.0, "cheekSquintLeft": 1.0, "cheekSquintRight": 1.0}


def test_surprise_0_raises_the_brows_widens_the_eyes_and_drops_the_jaw(library):
    w = arkit_weights(_profile(library, "surprise-0"))  # AU1 + AU2 + AU5 + AU26
    raised = ("browInnerUp", "browOuterUpLeft", "browOuterUpRight", "eyeWideLeft", "eyeWideRight")
    for shape in raised:
        assert w[shape] == pytest.approx(1.0, abs=1e-3), shape
    assert w["jawOpen"] == pytest.approx(220 / 800)  # AU26's open_jaw over AU27's, the widest
    # what the fit leaves elsewhere is small (the lips' values Greta gives AU26, drawn from AU12/15)
    assert max(v for k, v in w.items() if k not in (*raised, "jawOpen")) < 0.03


def test_single_faps_by_hand():
    """The rows that read one FAP: its value over the row's full value, clipped to 0..1 (the
    action-unit rows read the FACS fit, tested in test_facs.py)."""
    def direct(values):
        w = arkit_weights(values)
        return {s.name: round(w[s.name], 6) for s in arkit_map().shapes if s.fap is not None and w[s.name]}

    assert direct({3: 400}) == {"jawOpen": 0.5}
    assert direct({3: 1600}) == {"jawOpen": 1.0}  # clipped at 1
    assert direct({23: 30000}) == {"eyeLookOutLeft": 0.5}  # the left eye to the face's left
    assert direct({23: -30000, 24: 30000}) == {"eyeLookInLeft": 0.5, "eyeLookInRight": 0.5}
    assert direct({25: 20000, 26: -40000}) == {"eyeLookDownLeft": 0.5, "eyeLookUpRight": 1.0}
    assert direct({15: -105}) == {"jawLeft": 0.5}  # shift_jaw: positive is the face's right
    assert direct({14: 90}) == {"jawForward": 0.5}
    assert direct({45: 540}) == {"tongueOut": 0.5}


def test_a_smile_on_the_left_only_is_mouth_smile_left_only():
    left = {f: v * 0.5 for f, v in au_table()["AU12"].items() if fap_side(f) == "left"}
    half_midline = {f: v * 0.25 for f, v in au_table()["AU12"].items() if fap_side(f) is None}
    w = arkit_weights({f: round(v) for f, v in {**left, **half_midline}.items()})
    assert w["mouthSmileLeft"] == pytest.approx(0.5, abs=0.01) and w["mouthSmileRight"] < 0.01


def test_rotation_columns_are_degrees_over_180_with_the_recordings_signs():
    r = rotation_columns({49: 52360, 23: -26180, 26: 17453})  # 30, -15 and 10 degrees
    assert r["HeadYaw"] == pytest.approx(-30 / 180, abs=1e-5)  # towards the face's left: negative
    assert r["LeftEyeYaw"] == pytest.approx(15 / 180, abs=1e-5)
    assert r["RightEyePitch"] == pytest.approx(10 / 180, abs=1e-5)  # down: positive
    assert r["LeftEyeRoll"] == r["RightEyeRoll"] == 0


def test_timecodes_are_thirtieths_of_a_second_and_their_fraction():
    assert [timecode(k, 25) for k in (0, 1, 24, 25, 26)] == [
        "00:00:00:00.000", "00:00:00:01.200", "00:00:00:28.800", "00:00:01:00.000", "00:00:01:01.200"]
    assert timecode(1, 60) == "00:00:00:00.500" and timecode(30 * 3600, 30) == "01:00:00:00.000"


def test_the_table_has_the_52_shapes_each_with_its_source_and_what_it_cannot_express():
    table = arkit_map()
    assert table.columns == tuple(LIVE_LINK_FACE)
    docs = DOCS.read_text()
    for s in table.shapes:
        assert s.url.endswith(s.name.lower()) and s.source, s.name
        assert (s.au is None and s.fap is None) == bool(s.cannot and s.source.startswith("no ")), s.name
        assert f"`{s.name}`" in docs, f"docs/engines.md does not list {s.name}"
    blank = {s.name for s in table.shapes if s.au is None and s.fap is None}
    assert blank == {"mouthClose", "mouthLeft", "mouthRight", "mouthRollLower", "mouthRollUpper",
                     "mouthShrugUpper", "noseSneerLeft", "noseSneerRight"}


@given(st.dictionaries(st.sampled_from([3, 4, 5, 12, 13, 19, 20, 23, 25, 31, 33, 37, 41, 48, 49, 53, 59]),
                       st.integers(-2000, 2000), max_size=8))
def test_weights_are_the_52_shapes_within_0_and_1(values):
    values = {f: abs(v) if f in (3, 41) else v for f, v in values.items()}
    w = arkit_weights(values)
    assert list(w) == list(arkit_map().names)
    assert all(0.0 <= v <= 1.0 for v in w.values())
    assert all(w[s] == 0 for s in ("mouthClose", "noseSneerLeft", "mouthRollUpper"))


def _seconds(code: str) -> float:
    """A timecode read as Epic's Live Link Face importer reads it (30 fps: no frame past 30)."""
    hh, mm, ss, ff = code.split(":")
    return int(hh) * 3600 + int(mm) * 60 + int(ss) + float(ff) / 30


def test_the_live_link_face_csv_is_a_take_of_the_animation(exported):
    arkit = json.loads((exported / "arkit.json").read_text())
    apex = {e["name"]: e for e in arkit["expressions"]}
    timing = Timing(25, 0.5, 1.0, 0.5)
    files = sorted(p.name for p in exported.glob("*_livelink.csv"))
    assert files == ["depressed-0_livelink.csv", "joy-0_livelink.csv", "surprise-0_livelink.csv"]
    with (exported / "surprise-0_livelink.csv").open(newline="") as fh:
        reader = csv.DictReader(fh)
        assert tuple(reader.fieldnames or ()) == tuple(LIVE_LINK_FACE)
        rows = list(reader)
    assert len(rows) == timing.n_frames
    assert all(r["BlendShapeCount"] == "61" for r in rows)
    assert all(re.fullmatch(r"\d\d:\d\d:\d\d:\d\d\.\d{3}", r["Timecode"]) for r in rows)
    assert [_seconds(r["Timecode"]) for r in rows] == pytest.approx([k / 25 for k in range(len(rows))], abs=1e-3)
    envelope = timing.envelope()
    weights = apex["surprise-0"]["weights"]
    for row, k in zip(rows, envelope, strict=True):
        assert float(row["JawOpen"]) == pytest.approx(k * weights["jawOpen"], abs=1e-6)
        assert float(row["BrowInnerUp"]) == pytest.approx(k * weights["browInnerUp"], abs=1e-6)
    assert all(float(v) == 0 for key, v in rows[0].items() if key not in ("Timecode", "BlendShapeCount"))
