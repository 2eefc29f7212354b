"""Wrinkles driven by the FAPs that cause them (``fapreview/face/wrinkles.py``): forehead lines
when the brows rise, the furrow when they squeeze, nasolabial folds when the lip corners rise and
pull or the upper lip rises, the nose's wrinkle from FAPs 61-64; drawn only where and as strongly
as a FAP asks for them, shaped as real ones are (issue #19), and switched off on request."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fapreview.cli.main import main
from fapreview.face.render import RenderRequest
from fapreview.face.wrinkles import DRIVERS, intensities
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
    assert intensities({13: 260, 60: 260})["nasolabial_right"] == 1.0
    assert intensities({13: 260, 60: 260})["nasolabial_left"] == 0.0
    assert intensities({4: -300, 9: -300})["nasolabial_right"] == pytest.approx(0.5)  # from 150 to 450
    assert intensities({4: -100, 9: -100})["nasolabial_right"] == 0.0
    assert intensities({42: 300})["nasolabial_right"] == 0.0  # a cheek lift alone: FACS's AU6 has no furrow
    assert intensities({61: 240, 62: 240})["nose"] == 1.0 and intensities({64: -200})["nose"] == 1.0
    assert intensities({3: 800, 19: 500})["nose"] == 0.0


@pytest.mark.render
@pytest.mark.parametrize("values,where", [
    ({31: 300, 33: 300, 35: 300, 32: 300, 34: 300, 36: 300}, ("4.3", [0.0, 0.020, 0.0])),
    ({37: 150, 38: 150}, ("4.1", [-0.011, 0.004, 0.0])),
    ({41: 300, 59: 200}, ("8.3", [0.004, 0.008, 0.0])),
    ({61: 200, 62: 200, 63: 150}, ("9.3", [0.004, 0.030, -0.012])),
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


# ------------------------------------------------------------------ where real folds are (#19)
def centres(name):
    from fapreview.core.library import load_library
    from fapreview.core.profile import centre, round_half_away

    p = next(p for p in load_library().all_profiles() if p.name == name)
    return {f: round_half_away(centre(r)) for f, r in p.faps.items()}


@pytest.mark.parametrize("name", ["surprise-0", "surprise-1", "fear-0", "fear-1", "sadness-0"])
def test_no_nasolabial_fold_where_the_mouth_corners_do_not_rise(name):
    """Surprise and fear lift the cheeks a little and leave the lip corners: no nasolabial fold (a
    cheek lift drew one at full strength in surprise and fear-1)."""
    level = intensities(centres(name))
    assert level["nasolabial_left"] < 0.1 and level["nasolabial_right"] < 0.1, (name, level)
    assert intensities(centres("joy-0"))["nasolabial_left"] > 0.5  # a smile has them


def pattern(head, fold):
    """The fold's pattern over the face (SIZE x SIZE, rows up the face) and the face coordinates
    (x, y in metres) of its cells."""
    from fapreview.face import wrinkles

    maps = wrinkles.wrinkle_maps(head)
    ref = head.point("9.15")
    xs = (np.arange(wrinkles.SIZE) + 0.5) / wrinkles.SIZE * 2 * wrinkles.HALF_WIDTH - wrinkles.HALF_WIDTH
    ys = (np.arange(wrinkles.SIZE) + 0.5) / wrinkles.SIZE * (wrinkles.BELOW + wrinkles.ABOVE) + ref[1] - wrinkles.BELOW
    return maps.patterns[fold], xs, ys


def test_nasolabial_folds_end_at_the_lip_corners(head):
    """A nasolabial fold runs from beside the nose's wing to the lip's corner and ends there: none
    of it lies 1 mm or more below the corner (it ran on down towards the jaw)."""
    p, xs, ys = pattern(head, "nasolabial_left")
    corner = head.point("8.3")
    assert p[ys < corner[1] - 0.001].max() < 0.02
    wing = head.point("9.1")
    assert p[(ys > corner[1] + 0.004) & (ys < wing[1] - 0.002)].max() > 0.5  # and it is there above


def test_the_nose_wrinkle_is_no_box(head):
    """AU9's lines lie on the nose's upper sides: nothing crosses the bridge (two bars across it and
    two down its sides read as the box of a pair of glasses)."""
    p, xs, ys = pattern(head, "nose")
    bridge = np.abs(xs) < 0.002
    assert p[:, bridge].max() < 0.02
    sides = (np.abs(xs) > 0.003) & (np.abs(xs) < 0.012)
    assert p[:, sides].max() > 0.3


def test_forehead_lines_are_not_engraved_grooves(head):
    """The forehead's lines are uneven: their spacing varies by more than a tenth and each one's
    depth along its length by more than a third (four even, equally deep lines read as engraved)."""
    from scipy.signal import find_peaks

    p, xs, ys = pattern(head, "forehead_left")
    col = int(np.argmin(np.abs(xs - head.point("4.3")[0])))
    crests, _ = find_peaks(p[:, col], height=0.1)
    gaps = np.diff(ys[crests])
    assert len(crests) >= 3 and gaps.std() / gaps.mean() > 0.1, ys[crests]
    row = crests[0]
    line = p[row - 3:row + 4, (xs > head.point("4.1")[0] + 0.004) & (xs < head.point("4.5")[0] - 0.004)].max(0)
    assert line.min() < 0.67 * line.max(), (line.min(), line.max())


@pytest.mark.render
@pytest.mark.parametrize("name", ["joy-0", "joy-1", "disgust-0"])
def test_no_dark_band_under_the_lids_when_the_cheeks_lift(service, rig, head, name):
    """Under the lower lid, from a millimetre below its margin down to the cheek point (where they
    are in the pose), a lifted cheek leaves no band darker than the neutral face's darkest there (a
    dark band stayed under the lids whenever the cheek lifted, with the wrinkles off too), in the
    middle of the eye and towards its outer corner."""
    from fapreview.face.drawn import draw

    values = centres(name)
    pose, _ = draw(rig, values)
    neutral = rig.head.vertices
    off = service.render(RenderRequest.of(values, size=SIZE, wrinkles=False)).image.astype(float)
    base = service.render(RenderRequest.of({}, size=SIZE, wrinkles=False)).image.astype(float)

    def darkest(img, skin, offset):
        lid, cheek = skin[head.points["3.3"].vertex], skin[head.points["5.3"].vertex]
        c, r0 = project(head, lid + [offset, -0.001, 0.0], "front", SIZE)
        _, r1 = project(head, np.array([lid[0], cheek[1], cheek[2]]), "front", SIZE)
        lum = 0.299 * img[..., 0] + 0.587 * img[..., 1] + 0.114 * img[..., 2]
        return float(lum[r0:r1, c - 1:c + 2].mean(1).min())

    for offset in (0.0, 0.006):
        assert darkest(off, pose.skin, offset) >= 0.95 * darkest(base, neutral, offset), (name, offset)


# ------------------------------------------------- the texture only where a fold can reach (#19)
def _sample_linear(tex: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """What a linear, repeating sampler reads of ``tex`` (rows up the face, as the patterns) at
    each uv: the four texels round each point, weighted by nearness."""
    n = tex.shape[0]
    t = uv * n - 0.5
    i0 = np.floor(t).astype(int)
    w = t - i0
    out = np.zeros(len(uv))
    for du in (0, 1):
        for dv in (0, 1):
            weight = (w[:, 0] if du else 1 - w[:, 0]) * (w[:, 1] if dv else 1 - w[:, 1])
            out += weight * tex[(i0[:, 1] + dv) % n, (i0[:, 0] + du) % n]
    return out


@given(st.dictionaries(st.sampled_from(sorted(DRIVERS)), st.floats(0.03, 1.0), min_size=1))
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
def test_triangles_out_of_the_folds_reach_sample_only_white(head, levels):
    """Where no drawn fold reaches, a triangle drawn without the texture is drawn exactly as with
    it: every point of it (corners, edges' middles, centre) reads white in the texture."""
    from fapreview.face.pose import deform
    from fapreview.face.rig import build_rig
    from fapreview.face.scene import skin_part
    from fapreview.face.wrinkles import fold_reach, texture, wrinkle_maps

    maps = wrinkle_maps(head)
    skin = skin_part(head, deform(build_rig(head), {}, warn=False))
    uv, shading = skin.uv, texture(maps, levels)
    assert uv is not None and shading is not None
    reach = fold_reach(maps, uv, skin.faces)
    reached = np.logical_or.reduce([reach[f] for f in levels])
    tex = shading[::-1, :, 0].astype(float)  # rows up the face again
    corners = uv[skin.faces[~reached]]  # (k, 3, 2)
    points = np.concatenate([corners, (corners + np.roll(corners, 1, axis=1)) / 2,
                             corners.mean(axis=1, keepdims=True)], axis=1).reshape(-1, 2)
    assert _sample_linear(tex, points).min() >= 255 - 1e-9
    assert 0 < reached.mean() < 0.5  # the folds reach some triangles, not the face


@pytest.mark.render
def test_the_face_is_drawn_as_with_the_texture_on_every_triangle(head, monkeypatch):
    """Every fold at full strength with the lips parted (the tongue in the skin's primitive): the
    picture drawn with the texture only where a fold reaches is the picture drawn with it on every
    triangle."""
    from fapreview.face.drawn import draw
    from fapreview.face.gl import make_offscreen, pyrender_module
    from fapreview.face.render import _Scene
    from fapreview.face.wrinkles import drawn_folds, texture, wrinkle_maps

    values = {31: 300, 32: 300, 33: 300, 34: 300, 35: 300, 36: 300, 37: 150, 38: 150, 12: 300, 13: 300,
              59: 300, 60: 300, 61: 240, 62: 240, 63: 160, 3: 500, 5: -200}
    renderer = make_offscreen(160)
    try:
        scene = _Scene(pyrender_module(), head)
        pose, drawing = draw(scene.rig, values)
        folds = drawn_folds(drawing.values)
        assert len(folds) == 6 and scene.reach == {}
        shading = texture(wrinkle_maps(head), folds)
        pictures = []
        for everywhere in (False, True):
            if everywhere:
                monkeypatch.setattr(scene, "_reached", lambda part, folds: np.ones(len(part.faces), bool))
            scene.set_pose(pose, shading=shading, folds=folds)
            pictures.append(renderer.render(scene.scene)[0].copy())
        assert {"skin", "tongue"} <= set(scene.reach)  # the tongue was drawn, in the skin's primitive
        # the same but where the two primitives' triangles meet at the silhouette with equal
        # depth: drawn in another order, a few samples there take the other triangle
        differ = np.abs(pictures[0].astype(int) - pictures[1].astype(int)).max(axis=2)
        assert differ.max() <= 10 and (differ > 0).sum() <= 8, (differ.max(), (differ > 0).sum())
        scene.set_pose(pose)
        plain = renderer.render(scene.scene)[0]
        assert np.abs(plain.astype(int) - pictures[0].astype(int)).max() > 20  # and the folds show
    finally:
        renderer.delete()
