"""The glTF export: a file the Khronos validator accepts, whose morph targets are fapreview's own
deformation of each approved profile (read back with pygltflib), and which three.js draws as
fapreview draws it (the pictures compared)."""

from __future__ import annotations

import numpy as np
import pytest

from engine_helpers import Glb, assert_valid, face_mask, iou, mouth_box, mouth_mask, opening_mask
from fapreview.core.animation import Timing
from fapreview.core.expressions import centres
from fapreview.face.gltf import MOUTH_PARTS, MorphTarget, build_head_glb, head_parts, posed
from fapreview.face.render import RenderRequest
from fapreview.face.scene import BACKGROUND

#: How far the file may be from fapreview's own vertices (metres): the issue's bound.
TOLERANCE = 1e-5


def _expected(rig, values):
    """Each primitive's vertices as fapreview deforms the face for ``values``, mouth parts that
    the lips hide collapsed where the file's neutral face holds them."""
    neutral = head_parts(rig.head, posed(rig, {})[0])
    hidden = {p.name: p.positions[0] for p in neutral if p.name in MOUTH_PARTS}
    return head_parts(rig.head, posed(rig, values)[0], hidden)


def test_every_glb_the_export_writes_validates(exported):
    reports = assert_valid(exported / "approved.glb")
    info = reports[0]["info"]
    assert info["hasMorphTargets"] and info["hasTextures"] and info["animationCount"] == 3
    assert info["drawCallCount"] == 7  # skin, eyes, two arches, two gums, tongue


def test_one_morph_target_per_approved_profile_and_sample_with_its_provenance(glb, profiles):
    ids = [p["id"] for p in profiles["profiles"]]
    assert ids == ["surprise-0", "joy-0", "depressed-0"]
    expected = []
    for p in profiles["profiles"]:
        expected.append(p["id"])
        expected += [f"{p['id']}/sample{s['index'] + 1}" for s in p["samples"] if s["status"] == "approved"]
    assert glb.target_names == expected
    assert "surprise-0/sample2" not in expected  # rejected in the store
    extras = glb.mesh.extras["fapreview"]
    for p in profiles["profiles"]:
        assert extras[p["id"]]["provenance"] == p["provenance"]
        assert extras[p["id"]]["review"] == p["review"]
        assert extras[p["id"]]["values"] == {str(f): v for f, v in centres(p["faps"]).items() if v}
    assert len(glb.mesh.weights) == len(expected) and not any(glb.mesh.weights)


def test_neutral_and_each_target_at_weight_1_are_fapreviews_own_vertices(glb, rig, profiles):
    names = [p.name for p in _expected(rig, {})]
    assert names == ["skin", "eyes", "teeth_upper", "gums_upper", "teeth_lower", "gums_lower", "tongue"]
    for got, want in zip(glb.positions(None), _expected(rig, {}), strict=True):
        assert np.abs(got - want.positions).max() < TOLERANCE
    extras = glb.mesh.extras["fapreview"]
    for name in glb.target_names:
        values = {int(f): v for f, v in extras[name]["values"].items()}
        for got, want in zip(glb.positions(name), _expected(rig, values), strict=True):
            assert np.abs(got - want.positions).max() < TOLERANCE, (name, want.name)
    # surprise opens the mouth: its teeth are where the jaw took them, not collapsed
    surprise = glb.positions("surprise-0")[4]
    assert np.ptp(surprise, axis=0).min() > 0.005 and np.ptp(glb.positions(None)[4], axis=0).max() == 0


def test_rotations_are_baked_exactly(rig, tmp_path):
    """Jaw, eyeballs and head turned: the target is the vertices fapreview's rotations give."""
    values = {3: 700, 23: 25000, 24: 25000, 25: -12000, 26: -12000, 48: 9000, 49: -15000, 50: 6000}
    path = tmp_path / "turned.glb"
    path.write_bytes(build_head_glb(rig, [MorphTarget("turned", values)]).data)
    assert_valid(path)
    glb = Glb.read(path)
    for got, want in zip(glb.positions("turned"), _expected(rig, values), strict=True):
        assert np.abs(got - want.positions).max() < TOLERANCE, want.name
    moved = np.abs(glb.positions("turned")[1] - glb.positions(None)[1]).max()
    assert moved > 0.005  # the eyes did turn (and the head with them)


def test_each_profile_animates_neutral_apex_neutral_at_the_export_timing(glb, profiles):
    timing = Timing(25, 0.5, 1.0, 0.5)
    names = glb.target_names
    assert [a.name for a in glb.gltf.animations] == [p["id"] for p in profiles["profiles"]]
    for anim in glb.gltf.animations:
        sampler = anim.samplers[0]
        times = glb.array(sampler.input)[:, 0]
        weights = glb.array(sampler.output).reshape(len(times), len(names))
        assert sampler.interpolation == "LINEAR" and anim.channels[0].target.path == "weights"
        assert np.allclose(times, np.arange(timing.n_frames) / 25)
        k = names.index(anim.name)
        assert np.allclose(weights[:, k], timing.envelope())
        assert not np.delete(weights, k, axis=1).any()  # only its own target moves
        assert weights[0, k] == 0 and weights[timing.apex_frame, k] == 1 and weights[-1, k] == 0


@pytest.mark.slow
def test_three_js_draws_each_profile_as_fapreview_does(glb, exported, three, service, profiles, rig):
    """three.js (headless Chromium, WebGL on SwiftShader) with one morph weight at 1, beside
    fapreview's own render of the same values from the same camera (wrinkles off: the file has
    none): the head's silhouette and the mouth (lips and what they show) match."""
    path = exported / "approved.glb"
    for p in profiles["profiles"]:
        values = centres(p["faps"])
        ours = service.render(RenderRequest.of(values, size=512, wrinkles=False)).image
        theirs = three.shot(path, p["id"])
        box = mouth_box(rig, values, 512)
        assert iou(face_mask(theirs, BACKGROUND), face_mask(ours, BACKGROUND)) >= 0.95, p["id"]
        assert iou(mouth_mask(theirs, box), mouth_mask(ours, box)) >= 0.95, p["id"]
        opening = opening_mask(ours, box)
        if opening.sum() > 500:  # teeth and cavity large enough to compare
            assert iou(opening_mask(theirs, box), opening) >= 0.9, p["id"]
    assert set(three.targets()) == set(glb.target_names)
    # the measure tells faces apart: the neutral face's mouth is not surprise's
    surprise = centres(profiles["profiles"][0]["faps"])
    box = mouth_box(rig, surprise, 512)
    ours = service.render(RenderRequest.of(surprise, size=512, wrinkles=False)).image
    assert iou(mouth_mask(three.shot(path, None), box), mouth_mask(ours, box)) < 0.8
