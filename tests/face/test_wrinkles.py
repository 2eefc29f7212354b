"""Wrinkles driven by the FAPs that cause them (``fapreview/face/wrinkles.py``): forehead lines
when the brows rise, the furrow when they squeeze, nasolabial folds when the cheeks lift, the
nose's wrinkle from FAPs 61-64; drawn only where a FAP asks for them, and switched off on request."""

from __future__ import annotations

import numpy as np
import pytest

from fapreview.cli.main import main
from fapreview.face.render import RenderRequest
from fapreview.face.wrinkles import intensities
from face_helpers import project

SIZE = 320


def luminance(img, head, point, r=4, view="front"):
    c, row = project(head, point, view, SIZE)
    return img[row - r:row + r + 1, c - r:c + r + 1].astype(float).mean()


def test_each_fold_is_driven_by_its_faps():
    assert intensities({}) == {k: 0.0 for k in intensities({})}
    level = intensities({31: 130, 33: 130, 35: 130})
    assert level["forehead_left"] == pytest.approx(0.5) and level["forehead_right"] == 0.0
    assert intensities({37: 140, 38: 140})["furrow"] == 1.0
    assert intensities({31: -100, 32: -100})["furrow"] == pytest.approx(0.5)
    assert intensities({42: 300})["nasolabial_right"] == 1.0
    assert intensities({61: 70, 62: 70})["nose"] == 1.0 and intensities({64: -200})["nose"] == 1.0
    assert intensities({3: 800, 19: 500})["nose"] == 0.0


@pytest.mark.render
@pytest.mark.parametrize("values,where", [
    ({31: 300, 33: 300, 35: 300, 32: 300, 34: 300, 36: 300}, ("4.3", [0.0, 0.020, 0.0])),
    ({37: 150, 38: 150}, ("4.1", [-0.011, 0.004, 0.0])),
    ({41: 300, 59: 200}, ("8.3", [0.004, 0.008, 0.0])),
    ({61: 70, 62: 70, 63: 150}, ("9.3", [0.0, 0.020, -0.010])),
])
def test_a_fold_darkens_the_skin_where_it_lies(service, head, values, where):
    on = service.render(RenderRequest.of(values, size=SIZE)).image
    off = service.render(RenderRequest.of(values, size=SIZE, wrinkles=False)).image
    diff = np.abs(on.astype(int) - off.astype(int)).sum(2) > 12
    fp, offset = where
    c, r = project(head, head.point(fp) + offset, "front", SIZE)
    assert diff[r - 12:r + 13, c - 12:c + 13].sum() > 8, values  # lines near where FACS puts them
    assert (on.astype(int) <= off.astype(int) + 1).all()  # wrinkles only darken


@pytest.mark.render
def test_no_fold_is_drawn_where_no_fap_asks_for_one(service):
    for values in ({}, {3: 600, 19: 400, 5: -200}):
        a = service.render(RenderRequest.of(values, size=64)).image
        b = service.render(RenderRequest.of(values, size=64, wrinkles=False)).image
        assert np.array_equal(a, b), values


@pytest.mark.render
def test_no_wrinkles_flag(tmp_path):
    from PIL import Image

    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert main(["render", "--values", "31:300,32:300,33:300,34:300", "--size", "96", "-o", str(a)]) == 0
    assert main(["render", "--values", "31:300,32:300,33:300,34:300", "--size", "96", "--no-wrinkles",
                 "-o", str(b)]) == 0
    assert np.abs(np.asarray(Image.open(a), int) - np.asarray(Image.open(b), int)).max() > 20
