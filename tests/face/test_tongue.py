"""The generated tongue (``fapreview/face/tongue.py``): FAPs 43-47 move it as MPEG-4 says
(value x FAPU along the FAP's axis at its feature point), it turns with the jaw, it lies inside
the lower arch, and a render with the mouth open shows it."""

from __future__ import annotations

import numpy as np
import pytest

from fapreview.core.faps import FAPS
from fapreview.face.pose import deform, feature_point_position
from fapreview.face.render import RenderRequest
from fapreview.face.teeth import clearance
from face_helpers import SIZE, project


@pytest.mark.parametrize("fap,fp", [(43, "6.1"), (44, "6.1"), (45, "6.1"), (46, "6.2")])
def test_tongue_feature_points_move_by_value_times_fapu(rig, head, fap, fp):
    for value in (250, -250):
        pose = deform(rig, {fap: value}, warn=False)
        d = feature_point_position(rig, pose, fp) - head.point(fp)
        expected = value * head.fapu0.unit(fap) * np.asarray(FAPS[fap].axis, float)
        np.testing.assert_allclose(d, expected, atol=0.01 * abs(expected).max() + 1e-6)


def test_tongue_roll_raises_both_borders_into_a_u(rig, head):
    pose = deform(rig, {47: 20000}, warn=False)  # 0.2 rad
    rise = {fp: (feature_point_position(rig, pose, fp) - head.point(fp))[1] for fp in ("6.2", "6.3", "6.4")}
    assert abs(rise["6.2"]) < 1e-4
    for fp in ("6.3", "6.4"):
        assert rise[fp] == pytest.approx(np.tan(0.2) * abs(head.point(fp)[0]), rel=0.02), fp


def test_the_tongue_turns_with_the_jaw_and_lies_inside_the_lower_arch(rig, head):
    pose = deform(rig, {3: 500}, warn=False)
    tf = pose.teeth["lower"]
    assert pose.tongue is not None
    np.testing.assert_allclose(pose.tongue, head.tongue.vertices @ tf[:3, :3].T + tf[:3, 3], atol=1e-9)
    lower = head.teeth["lower"].vertices
    top = head.tongue.vertices[head.tongue.vertices[:, 1] > head.point("6.2")[1] - 0.002]
    assert np.abs(top[:, 0]).max() < np.abs(lower[:, 0]).max()
    assert top[:, 2].max() < lower[:, 2].max()
    # its top is in the mouth's air, not in the flesh
    assert np.percentile(clearance(top, head.vertices, head.faces), 10) > 0


@pytest.mark.render
def test_an_open_mouth_shows_the_tongue_and_the_tongue_tip_moves_in_the_render(service, rig, head):
    posed = feature_point_position(rig, deform(rig, {3: 700}, warn=False), "6.2")
    centre = project(head, posed + [0, 0, 0.004], size=SIZE)
    a = service.render(RenderRequest.of({3: 700}, size=SIZE)).image.astype(int)
    c, r = centre
    patch = a[r - 2:r + 3, c - 2:c + 3].reshape(-1, 3).mean(0)
    assert patch[0] > patch[2] + 40 and patch[0] > 90  # pink-red tongue, not the dark cavity
    b = service.render(RenderRequest.of({3: 700, 44: 600}, size=SIZE)).image.astype(int)
    assert np.abs(a - b).sum(2).astype(bool).sum() > 40  # raising the tip changes the picture
