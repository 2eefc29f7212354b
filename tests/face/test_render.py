"""Real offscreen renders (EGL or OSMesa, whichever this machine has): not blank, different from
neutral only where FAPs act, open jaw darkens the mouth, closed upper lids hide the iris."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from fapreview.face.errors import RenderRequestError
from fapreview.face.render import RenderRequest, RenderService
from face_helpers import SIZE, project

pytestmark = pytest.mark.render


def patch(img, centre, r=3):
    c, rr = centre
    return img[rr - r:rr + r + 1, c - r:c + r + 1].reshape(-1, 3).astype(float)


@pytest.fixture(scope="module")
def neutral(service):
    return service.render(RenderRequest(size=SIZE)).image


def test_a_render_is_not_blank(neutral):
    assert neutral.shape == (SIZE, SIZE, 3)
    background = np.array([0.86, 0.87, 0.89]) * 255
    face = np.abs(neutral.astype(float) - background).sum(2) > 30
    assert 0.25 < face.mean() < 0.8
    assert neutral.std() > 20


def test_a_render_differs_from_neutral_only_where_faps_act(service, head, neutral):
    img = service.render(RenderRequest.of({31: 300, 32: 300, 33: 300, 34: 300}, size=SIZE)).image
    diff = np.abs(img.astype(int) - neutral.astype(int)).sum(2) > 12
    rows = np.nonzero(diff.any(1))[0]
    assert diff.sum() > 100
    top_brow = project(head, head.point("4.3") + [0, 0.03, 0])[1]
    mouth = project(head, head.point("2.2"))[1]
    # changes above the mouth (brows, forehead, upper lids), none from the mouth down
    assert rows.max() < mouth - 10
    assert rows.min() > top_brow - 40


def test_open_jaw_darkens_the_mouth(service, head, neutral):
    img = service.render(RenderRequest.of({3: 700}, size=SIZE)).image
    centre = project(head, (head.point("2.2") + head.point("2.3")) / 2 + [0, -0.004, 0])
    before = patch(neutral, centre).mean()
    after = patch(img, centre).mean()
    assert after < 0.6 * before, (before, after)


def test_closing_the_upper_lids_hides_the_iris(service, head, neutral):
    img = service.render(RenderRequest.of({19: 1024, 20: 1024}, size=SIZE)).image
    skin = patch(neutral, project(head, head.point("9.3") + [0.0, 0.015, -0.01])).mean(0)
    for fp in ("3.5", "3.6"):
        c = project(head, head.point(fp))
        iris_before = patch(neutral, c, 1).mean(0)
        iris_after = patch(img, c, 1).mean(0)
        assert np.abs(iris_before - skin).sum() > 150  # the iris is dark and red-brown
        assert np.abs(iris_after - skin).sum() < 90, (fp, iris_after, skin)


def test_pair_and_heatmap_modes(service, head, neutral):
    pair = service.render(RenderRequest.of({3: 400}, size=SIZE, mode="pair")).image
    assert pair.shape == (SIZE, 2 * SIZE, 3)
    assert np.abs(pair[:, :SIZE].astype(int) - neutral.astype(int)).max() <= 2
    heat = service.render(RenderRequest.of({3: 400}, size=SIZE, mode="heatmap")).image
    chin = project(head, head.point("2.1") + [0, 0.004, 0])
    forehead = project(head, head.point("4.3") + [-0.03, 0.03, -0.005])
    r, g, b = patch(heat, chin).mean(0)
    assert r > b + 40  # moved a lot: red/yellow
    r, g, b = patch(heat, forehead).mean(0)
    assert b >= r - 5  # did not move: grey-blue


def test_three_quarter_view_differs(service, neutral):
    img = service.render(RenderRequest(size=SIZE, view="three-quarter")).image
    assert np.abs(img.astype(int) - neutral.astype(int)).mean() > 5


def test_submit_from_many_threads(service):
    from concurrent.futures import ThreadPoolExecutor

    reqs = [RenderRequest.of({3: 100 * k}, size=64) for k in range(6)]
    with ThreadPoolExecutor(3) as pool:
        images = list(pool.map(lambda r: service.render(r).image, reqs))
    assert all(i.shape == (64, 64, 3) for i in images)
    assert not np.array_equal(images[0], images[5])


def test_result_reports_what_was_not_shown(service):
    res = service.render(RenderRequest.of({65: 300, 31: 2000}, size=64))
    assert 65 in res.unsupported
    assert any("far outside" in w for w in res.warnings)
    assert res.png()[:8] == b"\x89PNG\r\n\x1a\n"


def test_requests_are_frozen_and_normalised():
    a = RenderRequest.of({31: 100, 3: 200, 4: 0})
    b = RenderRequest(values=((3, 200), (31, 100)))
    assert a == b and hash(a) == hash(b)
    with pytest.raises(RenderRequestError, match="view 'side'"):
        RenderRequest(view="side")
    with pytest.raises(RenderRequestError, match="size"):
        RenderRequest(size=5)


def test_service_names_what_the_head_cannot_show(service):
    cannot = service.unsupported()
    assert {29, 30, 65, 66, 67, 68} <= set(cannot)  # pupils and ears
    assert not {43, 44, 45, 46, 47} & set(cannot)  # the tongue shows (test_tongue.py)
    assert 3 not in cannot and 31 not in cannot
    assert all(isinstance(why, str) and why for why in cannot.values())


@pytest.mark.filterwarnings("error::pytest.PytestUnhandledThreadExceptionWarning")
def test_two_services_in_one_process_both_keep_working(service):
    # Closing one EGL service must not tear down the display the other one renders with.
    other = RenderService()
    other.render(RenderRequest(size=32))
    other.close()
    assert service.render(RenderRequest(size=32)).image.std() > 5


def test_osmesa_fallback_renders_too():
    code = ("from fapreview.face.render import RenderService, RenderRequest, choose_backend\n"
            "s = RenderService(); r = s.render(RenderRequest(size=64)); s.close()\n"
            "print(choose_backend(), r.image.std() > 10)")
    env = {**os.environ, "FAPREVIEW_GL": "osmesa"}
    env.pop("PYOPENGL_PLATFORM", None)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.split()[-2:] == ["osmesa", "True"]
