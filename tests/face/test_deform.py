"""The deformation against MPEG-4: each FAP's feature point moves by value x FAPU0/1024 along the
FAP's positive direction; skin outside its zone stays; left and right are not swapped.

Tolerance: 1 % of the expected displacement (plus 1 micrometre) for linear FAPs, measured on the
FAP's own axis; the off-axis motion must stay under 2 % (lids: they slide over the eyeball, so
their vertical component is exact and the forward one is free).
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

from fapreview.core.faps import FAPS
from fapreview.core.errors import FapValueError
from fapreview.core.values import check_values
from fapreview.face.errors import FaceWarning
from fapreview.face.pose import deform, feature_point_position
from fapreview.face.rotations import jaw_angle
from fapreview.face.rig import unsupported_faps
from fapreview.face.zones import ZONES

VALUE = 150  # big enough to measure, small enough that no skin reaches an eyeball (the guard wins there)
LINEAR = sorted(ZONES)  # every skin FAP with a zone


def moved(rig, values, fp):
    return feature_point_position(rig, deform(rig, values, warn=False), fp) - rig.head.point(fp)


#: A lip corner's inner and outer point lie 2.8 mm apart on this head: either alone cannot move
#: far sideways without passing the other (limits.py keeps them apart), so each is tested with
#: its partner moving alike.
PARTNER = {6: 53, 53: 6, 7: 54, 54: 7}


def with_partner(fap, value):
    return {fap: value, PARTNER[fap]: value} if fap in PARTNER else {fap: value}


def drawn(rig, values):
    """The values a pose is drawn with: as asked, except where the head shows less (limits.py,
    reported in Pose.clamps; a FAP alone past its measured range, a lip corner past the other)."""
    pose = deform(rig, values, warn=False)
    out = dict(values)
    out.update({c.fap: c.shown for c in pose.clamps})
    return out


@pytest.fixture(scope="module")
def zones_only(rig):
    """The rig without its ordering guards: the influence zones alone (the guards, which move a
    passive lip or lid out of the way of a driven one, are tested on their own below)."""
    return dataclasses.replace(rig, order_guards=())


@pytest.mark.parametrize("fap", LINEAR)
def test_feature_point_moves_by_value_times_fapu(rig, head, fap):
    zone = ZONES[fap]
    d = moved(rig, with_partner(fap, VALUE), zone.fp)
    axis = np.asarray(FAPS[fap].axis)
    value = drawn(rig, with_partner(fap, VALUE))[fap]  # VALUE, or what the head shows and says it does
    assert value >= 0.4 * VALUE, fap
    expected = value * head.fapu0.unit(fap)
    along = float(d @ axis)
    assert along == pytest.approx(expected, rel=0.01, abs=1e-6), (fap, d)
    off = d - along * axis
    if zone.direction == "lid" or zone.kind == "cheek":
        off[2] = 0.0  # lids slide over the eyeball, a cheek over its bone: forward motion is free
    assert np.linalg.norm(off) <= 0.02 * expected + 1e-6, (fap, d)


@pytest.mark.parametrize("fap", [4, 31, 19, 61, 12, 53, 39, 41, 5, 20])
def test_negative_values_move_the_other_way(zones_only, head, fap):
    fp = ZONES[fap].fp
    value = min(200, drawn(zones_only, with_partner(fap, 200))[fap], -drawn(zones_only, with_partner(fap, -200))[fap])
    assert value >= 100, fap
    d_pos = moved(zones_only, with_partner(fap, value), fp)
    d_neg = moved(zones_only, with_partner(fap, -value), fp)
    np.testing.assert_allclose(d_neg, -d_pos, atol=1e-7)


def reach(head, fap):
    """How far from its feature point a FAP's skin may move: its zone's radius, or for the lips'
    bands (``lips.py``) the mouth and the skin round it (corners and chin boss: to the cheek, the
    nose's base and below the chin boss, within 0.9 MW0 of the point)."""
    from fapreview.face.lips import CHIN_FAP, CONTOURS, STRETCH

    banded = {f for nodes in CONTOURS.values() for _, f in nodes} | {f for f, _, _ in STRETCH} | {CHIN_FAP}
    zone = ZONES[fap]
    return (0.9 * head.fapu0.MW0, 1.0) if fap in banded else (zone.radius * getattr(head.fapu0, zone.scale),
                                                                zone.squash_x)


@pytest.mark.parametrize("fap", LINEAR)
def test_skin_outside_the_zone_does_not_move(zones_only, head, fap):
    pose = deform(zones_only, {fap: VALUE}, warn=False)
    zone = ZONES[fap]
    radius, squash = reach(head, fap)
    delta = head.vertices - head.point(zone.fp)
    delta[:, 0] *= squash
    far = np.linalg.norm(delta, axis=1) > radius * 1.0001
    if fap in (19, 20):  # the upper lids' zone is MakeHuman's closure map
        far = np.asarray(head.maps[f"lid_upper_{'left' if fap == 19 else 'right'}"]) == 0
    shift = np.linalg.norm(pose.skin - head.vertices, axis=1)
    assert far.sum() > 1000
    assert shift[far].max() < 1e-9, fap


# (left FAP, right FAP) pairs: the left one moves only x > 0 beyond the midline ramp, and vice versa
PAIRS = [(6, 7), (12, 13), (53, 54), (59, 60), (8, 9), (10, 11), (55, 56), (57, 58), (19, 20), (21, 22),
         (31, 32), (33, 34), (35, 36), (37, 38), (39, 40), (41, 42), (61, 62)]


@pytest.mark.parametrize("left,right", PAIRS)
def test_left_and_right_are_not_swapped(zones_only, head, left, right):
    rig = zones_only
    from fapreview.face.regions import side_ramp_width

    x = head.vertices[:, 0]
    for fap, sign in ((left, 1), (right, -1)):
        fp = head.point(ZONES[fap].fp)
        assert np.sign(fp[0]) == sign, f"FAP {fap} ({FAPS[fap].name}) sits on the wrong side"
        pose = deform(rig, {fap: VALUE}, warn=False)
        shift = np.linalg.norm(pose.skin - head.vertices, axis=1)
        other = sign * x < -side_ramp_width(fp[0]) - 1e-6
        assert shift[other].max() < 1e-9, fap
        assert shift[sign * x > 0].max() > 0.5 * drawn(rig, {fap: VALUE})[fap] * head.fapu0.unit(fap)


def test_the_lips_do_not_follow_each_other(rig, head):
    """Parting (or pushing forward) one lip leaves the other where it is."""
    upper = [head.points[p].vertex for p in ("2.2", "8.1")]
    lower = [head.points[p].vertex for p in ("2.3", "8.2")]
    for fap, value, stay in ((5, -400, upper), (52, -400, upper), (10, -400, upper), (16, 400, upper),
                             (4, -400, lower), (51, -400, lower), (17, 400, lower)):
        pose = deform(rig, {fap: value}, warn=False)
        assert np.abs(pose.skin[stay] - head.vertices[stay]).max() < 1e-6, fap


def lip_arcs(head):
    """(upper, lower) vertex pairs of the innermost lip loop, matched by x in the neutral face."""
    m = np.asarray(head.maps["lip_contact"])
    up, lo = np.nonzero(m > 0.5)[0], np.nonzero(m < -0.5)[0]
    x = head.vertices[:, 0]
    return np.array([up[np.argmin(np.abs(x[up] - x[k]))] for k in lo]), lo


def test_a_lip_pressed_against_the_other_pushes_it_and_keeps_its_own_place(rig, head):
    up, lo = lip_arcs(head)
    floor = np.minimum(head.vertices[up, 1] - head.vertices[lo, 1], 0.0)  # a few touch slightly crossed
    for fap, value in ((5, 400), (10, 500), (4, 300), (8, 400), (52, 600)):
        pose = deform(rig, {fap: value}, warn=False)
        gap = pose.skin[up, 1] - pose.skin[lo, 1]
        assert (gap - floor).min() > -1e-5, (fap, (gap - floor).min())
        d = moved(rig, {fap: value}, ZONES[fap].fp)
        shown = drawn(rig, {fap: value})[fap]  # past its measured range the head draws less, and says so
        assert shown >= 0.5 * value
        assert d @ np.asarray(FAPS[fap].axis) == pytest.approx(shown * head.fapu0.unit(fap), rel=0.01), fap


def test_the_lids_do_not_follow_each_other(rig, head):
    for fap, other in ((19, "3.3"), (20, "3.4"), (21, "3.1"), (22, "3.2")):
        v = head.points[other].vertex
        pose = deform(rig, {fap: 500}, warn=False)
        assert np.abs(pose.skin[v] - head.vertices[v]).max() < 1e-6, fap


def test_neighbouring_points_of_a_family_stay_exact(rig, head):
    """Raising a whole brow: each point moves by its own FAP, not by the sum of the zones."""
    values = {31: 200, 33: 300, 35: 100}
    for fap, value in values.items():
        d = moved(rig, values, ZONES[fap].fp)
        assert d[1] == pytest.approx(value * head.fapu0.unit(fap), rel=0.01)


def test_open_jaw_lowers_the_chin_and_the_upper_lip_stays(rig, head):
    value = 600
    d = moved(rig, {3: value}, "2.1")
    assert -d[1] == pytest.approx(value * head.fapu0.unit(3), rel=0.001)
    assert d[2] < 0  # the chin swings back about the joint
    for fp in ("2.2", "8.1", "9.15", "3.1"):
        assert np.linalg.norm(moved(rig, {3: value}, fp)) < 1e-6, fp
    assert moved(rig, {3: value}, "2.3")[1] < -0.5 * value * head.fapu0.unit(3)


def test_jaw_angle_solves_the_chin_drop(head):
    drop = 0.012
    theta = jaw_angle(head, drop)
    assert 0 < theta < math.radians(40)


def test_eyeballs_rotate_about_their_centres(rig, head):
    # yaw_l positive looks to the face's left (+x); pitch positive looks down
    for fap, axis, k in ((23, 0, +1), (24, 0, +1), (25, 1, -1), (26, 1, -1)):
        fp = "3.5" if fap in (23, 25) else "3.6"
        pose = deform(rig, {fap: 20000}, warn=False)
        d = feature_point_position(rig, pose, fp) - head.point(fp)
        assert k * d[axis] > 0.001, fap
        side = "left" if fp == "3.5" else "right"
        eye = head.eyes[side]
        r0 = np.linalg.norm(eye.vertices - eye.centre, axis=1)
        r1 = np.linalg.norm(pose.eyes[side] - eye.centre, axis=1)
        np.testing.assert_allclose(r1, r0, atol=1e-9)
        other = "right" if side == "left" else "left"
        np.testing.assert_allclose(pose.eyes[other], head.eyes[other].vertices)


def test_head_rotations_turn_about_7_1(rig, head):
    c = head.point("7.1")
    for fap, k, axis in ((48, -1, 1), (49, +1, 0), (50, -1, 0)):  # pitch down, yaw left, roll right
        pose = deform(rig, {fap: 10000}, warn=False)
        top = head.points["9.3"].vertex if fap != 50 else int(np.argmax(head.vertices[:, 1]))
        d = pose.skin[top] - head.vertices[top]
        assert k * d[axis] > 0, fap
        r0 = np.linalg.norm(head.vertices[top] - c)
        assert np.linalg.norm(pose.skin[top] - c) == pytest.approx(r0, rel=1e-9)
    neck = int(np.argmin(head.vertices[:, 1]))
    pose = deform(rig, {49: 20000}, warn=False)
    assert np.linalg.norm(pose.skin[neck] - head.vertices[neck]) < 1e-9


def test_closing_lids_do_not_cut_into_the_eyeball(rig, head):
    pose = deform(rig, {19: 1080, 20: 1080, 41: 600, 42: 600}, warn=False)
    for side, (near, floor, _) in rig.eye_guard.items():
        r = np.linalg.norm(pose.skin[near] - head.eyes[side].centre, axis=1)
        assert (r >= floor - 1e-9).all()


def test_unsupported_faps_are_named(head):
    # (FAP 44 was named here until the head had a tongue: tests/face/test_tongue.py)
    got = unsupported_faps({44: 100, 29: 50, 3: 200, 65: 0, 66: 40}, head)
    assert set(got) == {66, 29}
    assert "ear" in got[66] and "pupil" in got[29]
    rig_missing = unsupported_faps({67: 10}, head)
    assert "ear" in rig_missing[67]


def test_deform_warns_about_what_it_cannot_show(rig):
    with pytest.warns(FaceWarning, match="FAP 65"):
        deform(rig, {65: 300, 3: 100})


def test_implausible_values_warn_and_absurd_ones_fail(rig):
    assert any("far outside" in w for w in check_values({31: 2000}))
    assert check_values({31: 300, 49: 60000}) == []
    with pytest.raises(FapValueError, match="more than 8 times"):
        check_values({3: 100000})
    with pytest.raises(FapValueError, match="degrees"):
        deform(rig, {49: 400000})
    with pytest.warns(FaceWarning) as caught:
        deform(rig, {5: 4000})
    assert any("far outside" in str(w.message) for w in caught)
    from fapreview.face.drawn import draw

    assert any("FAP 5 (" in m and "past what this head can show" in m for m in draw(rig, {5: 4000})[1].warnings())


def test_all_faps_at_once_is_finite_and_fast_enough_to_call(rig):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FaceWarning)
        pose = deform(rig, {f: 150 for f in range(3, 69)})
    assert np.isfinite(pose.skin).all() and np.isfinite(pose.normals).all()


def test_the_lid_faps_signs_on_this_head(rig, head):
    """MPEG-4 (mpeg4.md): close_t_*_eyelid (19/20) positive moves the upper lid down, and
    close_b_*_eyelid (21/22) positive moves the lower lid up: positive closes the eye, negative
    opens it. The paper's sadness-0 (Table 2) and the depressed it makes have 19-22 negative,
    so on this head their eyes open wider (README, "The face")."""
    for fap, fp, closes in ((19, "3.1", -1), (20, "3.2", -1), (21, "3.3", 1), (22, "3.4", 1)):
        for sign in (1, -1):
            dy = moved(rig, {fap: sign * 200}, fp)[1]
            assert np.sign(dy) == sign * closes, (fap, sign)
    from fapreview.core.library import load_library

    sad = next(p for p in load_library().all_profiles() if p.name == "sadness-0")
    assert all(hi < 0 for f, (lo, hi) in sad.faps.items() if f in (19, 20, 21, 22))
    values = {f: int(round((lo + hi) / 2)) for f, (lo, hi) in sad.faps.items()}
    pose = deform(rig, values, warn=False)
    gap0 = head.point("3.1")[1] - head.point("3.3")[1]
    gap = pose.skin[head.points["3.1"].vertex, 1] - pose.skin[head.points["3.3"].vertex, 1]
    assert gap > gap0 + 0.001  # the eye opens by more than a millimetre
