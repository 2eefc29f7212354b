"""The eyebrows as a raised strip riding on the skin (``fapreview/face/brows.py``): it follows
every brow FAP as the skin under it does, stands off the skin, and a brow raise moves it
visibly in the three-quarter view."""

from __future__ import annotations

import numpy as np
import pytest

from fapreview.face.brows import LIFT, brow_strips, strip_vertices
from fapreview.face.pose import deform
from fapreview.face.render import RenderRequest
from face_helpers import project

RAISE = {31: 250, 33: 250, 35: 250, 32: 250, 34: 250, 36: 250}


def test_the_strips_follow_the_brows_and_stand_off_the_skin(rig, head):
    strips = brow_strips(head)
    assert strips is not None and len(strips.faces) > 200
    neutral = deform(rig, {}, warn=False)
    raised = deform(rig, {**RAISE, 37: 100, 38: 100}, warn=False)
    v0 = strip_vertices(strips, head.faces, neutral.skin, neutral.normals)
    v1 = strip_vertices(strips, head.faces, raised.skin, raised.normals)
    corners = head.faces[strips.tri]
    skin_moved = ((raised.skin[corners] - neutral.skin[corners]) * strips.bary[:, :, None]).sum(1)
    np.testing.assert_allclose(v1 - v0, skin_moved, atol=3e-4)  # rides on the skin
    assert (v1 - v0)[:, 1].mean() > 0.5 * 250 * head.fapu0.unit(31)
    on = (neutral.skin[corners] * strips.bary[:, :, None]).sum(1)
    lift = np.linalg.norm(v0 - on, axis=1)
    assert lift.min() > 0.05 * LIFT and lift.max() <= LIFT + 1e-9 and np.median(lift) > 0.3 * LIFT


@pytest.mark.render
def test_a_brow_raise_moves_the_dark_brow_in_the_three_quarter_view(service, head):
    def brow_rows(values):
        img = service.render(RenderRequest.of(values, size=512, view="three-quarter")).image.astype(int)
        c, r = project(head, head.point("4.3"), "three-quarter", 512)
        win = img[r - 40:r + 40, c - 25:c + 25]
        dark = win.sum(2) < np.percentile(win.sum(2), 12)
        return np.nonzero(dark)[0].mean() + r - 40, win, dark

    row0, win0, dark0 = brow_rows({})
    row1, _, _ = brow_rows(RAISE)
    c, r0 = project(head, head.point("4.3"), "three-quarter", 512)
    _, r1 = project(head, head.point("4.3") + [0, 250 * head.fapu0.unit(33), 0], "three-quarter", 512)
    assert row0 - row1 > 0.6 * (r0 - r1)  # the brow rose with its FAPs
    # the brow reads dark against the forehead, not as a faint tint
    assert win0[dark0].mean() < 0.7 * win0[~dark0].mean()  # (the painted band: 0.76)
