"""The generated teeth (``fapreview/face/teeth.py``, stored in head.npz by meshes/build_head.py):
real renders and vertex checks. Hidden while the lips are closed, shown when the jaw drops, the
lower arch rigid with the jaw, the upper arch with the head, both inside the mouth."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from fapreview.core.faps import FAPS
from fapreview.face.pose import deform, jaw_angle, rot_x, rot_y, teeth_vertices
from fapreview.face.rig import build_rig
from fapreview.face.mesh import DEFAULT_MESH_DIR, load_head
from fapreview.face.render import RenderRequest
from fapreview.face.teeth import CLEARANCE, clearance
from face_helpers import SIZE, project


@pytest.fixture(scope="module")
def toothless(tmp_path_factory):
    """The default head without its teeth arrays (another head given with --mesh)."""
    d = tmp_path_factory.mktemp("toothless") / "head"
    shutil.copytree(DEFAULT_MESH_DIR, d)
    with np.load(d / "head.npz") as z:
        arrays = {k: z[k] for k in z.files if not k.startswith("teeth_")}
    np.savez_compressed(d / "head.npz", **arrays)
    return d


def mouth_box(head):
    """Rows and columns of the mouth opening's region in a front render."""
    left, _ = project(head, head.point("8.3"))
    right, _ = project(head, head.point("8.4"))
    top = project(head, head.point("8.1"))[1]
    bottom = project(head, head.point("2.1"))[1]
    return slice(top, bottom), slice(right, left + 1)


def light(img):
    """Tooth-coloured pixels: bright and nearly grey (skin and lips are saturated, the cavity dark)."""
    x = img.astype(int)
    return (x.min(2) > 140) & (x.max(2) - x.min(2) < 45)


def test_the_default_head_has_two_arches(head):
    assert set(head.teeth) == {"upper", "lower"}
    for arch in head.teeth.values():
        assert len(arch.vertices) > 500 and arch.faces.max() < len(arch.vertices)
        assert arch.colors.shape == (len(arch.vertices), 4)


def test_teeth_are_inside_the_mouth_at_neutral(head):
    for arch in head.teeth.values():
        d = clearance(arch.vertices, head.vertices, head.faces)
        assert d.min() >= CLEARANCE * 0.9, d.min()


def test_lower_teeth_stay_inside_the_mouth_when_it_opens(head, rig):
    # up to a moderate opening; wider, the arch's bottom sinks into the floor of the mouth, which
    # follows the jaw only partly (meshes/README.md, "What is still imperfect")
    pose = deform(rig, {3: 300})
    d = clearance(teeth_vertices(rig, pose, "lower"), pose.skin, head.faces)
    assert d.min() > 0, d.min()


def test_lower_teeth_turn_with_the_jaw_upper_teeth_stay(head, rig):
    pose = deform(rig, {3: 600})
    theta = jaw_angle(head, 600 * head.fapu0.unit(3))
    joint = head.pivots["jaw"]
    lower = head.teeth["lower"].vertices
    expected = (lower - joint) @ rot_x(theta).T + joint
    np.testing.assert_allclose(teeth_vertices(rig, pose, "lower"), expected, atol=1e-9)
    # the same rotation as the skin that follows the jaw fully (the chin, 2.1)
    chin = head.points["2.1"].vertex
    np.testing.assert_allclose(pose.skin[chin], (head.vertices[chin] - joint) @ rot_x(theta).T + joint,
                               atol=1e-6)
    drop = lower[:, 1] - teeth_vertices(rig, pose, "lower")[:, 1]
    assert drop.min() > 0.004  # every lower tooth went down, the incisors most
    np.testing.assert_allclose(teeth_vertices(rig, pose, "upper"), head.teeth["upper"].vertices)


def test_thrust_and_shift_move_the_lower_teeth_like_the_jaw(head, rig):
    pose = deform(rig, {14: 200, 15: -150}, warn=False)
    shown = {14: 200, 15: -150, **{c.fap: c.shown for c in pose.clamps}}  # (shift_jaw: the head shows less)
    shift = teeth_vertices(rig, pose, "lower") - head.teeth["lower"].vertices
    expected = (shown[15] * head.fapu0.unit(15) * np.asarray(FAPS[15].axis, float)
                + shown[14] * head.fapu0.unit(14) * np.asarray(FAPS[14].axis, float))
    np.testing.assert_allclose(shift, np.tile(expected, (len(shift), 1)), atol=1e-9)
    assert expected[2] > 0 and expected[0] != 0  # forward and sideways


def test_upper_teeth_turn_with_the_head(head, rig):
    pose = deform(rig, {49: 20000})
    r = rot_y(20000 * 1e-5)
    c = head.pivots["7.1"]
    for name in ("upper", "lower"):
        v = head.teeth[name].vertices
        np.testing.assert_allclose(teeth_vertices(rig, pose, name), (v - c) @ r.T + c, atol=1e-9)


@pytest.mark.render
def test_open_jaw_shows_teeth_in_the_mouth(service, head, toothless):
    rows, cols = mouth_box(head)
    neutral = light(service.render(RenderRequest(size=SIZE)).image[rows, cols])
    open_ = light(service.render(RenderRequest.of({3: 600}, size=SIZE)).image[rows, cols])
    cavity = light(service.render(RenderRequest.of({3: 600}, size=SIZE, mesh_dir=str(toothless))).image[rows, cols])
    # tooth-coloured pixels appear with the jaw open, where the toothless head shows the cavity
    assert (open_ & ~cavity).sum() > 150, (open_ & ~cavity).sum()
    assert (open_ & ~neutral).sum() > 150


@pytest.mark.render
def test_teeth_are_invisible_at_neutral_and_optional(service, head, toothless):
    other = load_head(toothless)
    assert dict(other.teeth) == {}
    pose = deform(build_rig(other), {3: 600})
    assert dict(pose.teeth) == {}
    for view in ("front", "three-quarter"):
        with_teeth = service.render(RenderRequest(size=SIZE, view=view)).image
        without = service.render(RenderRequest(size=SIZE, view=view, mesh_dir=str(toothless))).image
        assert np.abs(with_teeth.astype(int) - without.astype(int)).max() <= 2, view
    # a closed mouth that moves (lips pushed forward, brows) shows no teeth either
    for values in ({16: 150, 17: 150}, {31: 200, 32: 200}):
        a = service.render(RenderRequest.of(values, size=SIZE)).image
        b = service.render(RenderRequest.of(values, size=SIZE, mesh_dir=str(toothless))).image
        assert np.abs(a.astype(int) - b.astype(int)).max() <= 2, values
    # and with the jaw open the toothless head renders its dark cavity


def test_gums_hold_every_tooth_at_its_neck(head):
    """Each generated tooth sits in a gum collar: the gum reaches over its neck (so no tooth
    floats in the dark cavity when the lower lip drops) but leaves most of its crown bare."""
    for name in ("upper", "lower"):
        teeth = head.teeth[name].vertices.reshape(14, -1, 3)
        gums = head.gums[name].vertices.reshape(14, -1, 3)
        for tooth, gum in zip(teeth, gums, strict=True):
            height = np.ptp(tooth[:, 1])
            if name == "upper":
                covered = tooth[:, 1].max() - gum[:, 1].min()
                reach = gum[:, 1].max() - tooth[:, 1].max()
            else:
                covered = gum[:, 1].max() - tooth[:, 1].min()
                reach = tooth[:, 1].min() - gum[:, 1].min()
            assert 0.05 * height < covered < 0.45 * height, name
            assert reach > 0.5 * height, name


@pytest.mark.render
def test_a_dropped_lower_lip_shows_gums_under_the_lower_teeth(service, head, rig):
    values = {3: 700, 5: -500, 10: -500, 11: -500, 52: -500, 57: -500, 58: -500}
    pose = deform(rig, values, warn=False)
    lower = teeth_vertices(rig, pose, "lower")
    front = lower[np.abs(lower[:, 0]) < 0.004]
    below = front[np.argmin(front[:, 1])] + [0, -0.0015, 0.001]
    img = service.render(RenderRequest.of(values, size=512)).image.astype(int)
    c, r = project(head, below, size=512)
    rgb = img[r - 2:r + 3, c - 2:c + 3].reshape(-1, 3).mean(0)
    assert rgb[0] > 150 and rgb[0] > rgb[1] + 45, rgb  # pink gum, not the dark cavity


def test_the_crowns_have_the_shapes_of_their_kinds(head):
    """No more boxes: an incisor thins to a blade at its biting edge, a canine narrows to a
    point, and the enamel is yellower at the neck than at the edge."""
    teeth = head.teeth["upper"].vertices.reshape(14, -1, 3)
    colors = head.teeth["upper"].colors.reshape(14, -1, 4).astype(int)

    def spread(tooth, share, axis):
        y = tooth[:, 1]
        lo, hi = y.min(), y.max()
        band = tooth[np.abs(y - (hi - share * (hi - lo))) < 0.12 * (hi - lo)]  # share 0: neck, 1: edge
        centred = band - band.mean(0)
        return np.ptp(centred @ axis)

    def axes(tooth):
        # along the arch (u) and outward (w) for this tooth, from its flattest directions
        xz = tooth[:, [0, 2]] - tooth[:, [0, 2]].mean(0)
        _, _, vt = np.linalg.svd(xz, full_matrices=False)
        return np.array([vt[0, 0], 0.0, vt[0, 1]]), np.array([vt[1, 0], 0.0, vt[1, 1]])

    u, w = axes(teeth[0])
    assert spread(teeth[0], 0.95, w) < 0.6 * spread(teeth[0], 0.1, w)  # incisor: a blade at the edge
    u, w = axes(teeth[2])
    assert spread(teeth[2], 0.95, u) < 0.7 * spread(teeth[2], 0.3, u)  # canine: pointed
    yellow = colors[0][:, 0] - colors[0][:, 2]
    y = teeth[0][:, 1]
    assert yellow[y > np.percentile(y, 80)].mean() > yellow[y < np.percentile(y, 20)].mean() + 10
