"""What the expert sees must be the profile being judged (issue #19): every archetype profile of the
packaged library, at its range centres and both ends, is drawn FAP by FAP at what it asks (at least
90 % of each value at the centres, 75 % at the ends), left and right FAPs asked alike are drawn
alike (within 5 %), the drawn face has no fault of the mesh check, and the drawn values are where
the feature points really are."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from fapreview.core.faps import FAPS, LEFT_RIGHT
from fapreview.core.library import load_library
from fapreview.face.checkrun import CENTRE_SHARE, END_SHARE, PAIR_TOLERANCE, settings
from fapreview.face.drawn import PUSH_SHOWN, draw
from fapreview.face.pose import deform, feature_point_position
from fapreview.face.quality import check_pose
from fapreview.face.zones import ZONES

PROFILES = [p.name for p in load_library().all_profiles()]


@functools.cache
def profile(name):
    return next(p for p in load_library().all_profiles() if p.name == name)


def test_the_library_has_the_twelve_archetype_profiles():
    assert len(PROFILES) == 12
    assert {p.split("-")[0] for p in PROFILES} == {"joy", "sadness", "anger", "fear", "disgust", "surprise"}


def assert_drawn_as_asked(drawing, values, share, where):
    """Every FAP asked drawn at ``share`` of its value or more, every pair asked alike drawn alike."""
    assert drawing.faults == (), where
    for fap, value in values.items():
        if not value:
            continue
        d = drawing.faps[fap]
        assert d.asked == value and d.shown
        assert d.drawn / value >= share, (*where, fap, value, d.drawn, d.why)
    for left, right in LEFT_RIGHT:
        if values.get(left) and values.get(left) == values.get(right):
            a, b = drawing.faps[left].drawn, drawing.faps[right].drawn
            assert abs(a - b) <= PAIR_TOLERANCE * max(abs(a), abs(b)), (*where, left, a, b)


@pytest.mark.parametrize("name", PROFILES)
def test_every_archetype_is_drawn_as_asked(rig, name):
    for what, values, share in settings(profile(name).faps):
        pose, drawing = draw(rig, values)
        assert check_pose(rig, pose) == (), (name, what)
        assert_drawn_as_asked(drawing, values, share, (name, what))


@pytest.mark.render
@pytest.mark.parametrize("view", ["front", "three-quarter"])
def test_the_renders_of_every_archetype_draw_it_as_asked_in_both_views(service, view):
    """What the renderer draws in each view (``RenderResult.drawing``, the values the face on
    screen shows) is what it was asked, to the same shares, at the centres and both ends of each
    of the twelve profiles; the render is small: the drawing does not depend on the picture."""
    from fapreview.face.render import RenderRequest

    for name in PROFILES:
        for what, values, share in settings(profile(name).faps):
            result = service.render(RenderRequest.of(values, size=64, view=view))
            assert result.drawing is not None
            assert_drawn_as_asked(result.drawing, values, share, (name, what, view))


def test_the_shares_are_the_issues():
    assert (CENTRE_SHARE, END_SHARE, PAIR_TOLERANCE) == (0.9, 0.75, 0.05)


#: Skin FAPs whose feature point no other FAP of the profiles moves along the same axis (a lip
#: corner's vertical and horizontal FAPs act on one point, but along different axes).
MEASURED = sorted(f for f in ZONES if FAPS[f].feature_point not in ("3.5", "3.6"))


#: The head's couplings between FAPs on one feature point (``zones.py``, ``lips.py``): a cheek lift
#: raises the lower lid's margin with it (FACS AU6's narrowing of the eye), and a lip corner pulled
#: outwards takes the middle of the cheek (5.1, 5.2) along.
COUPLED = {21: (41,), 22: (42,), 39: (53,), 40: (54,)}


def own_motion(rig, pose, jaw_only, fp):
    """How far a feature point moved in ``pose`` by its own FAPs: from where the jaw alone takes it,
    and for a point that turns wholly with the jaw (the lower lip) in the jaw's own frame."""
    head = rig.head
    k = head.points[fp].vertex
    if rig.jaw is not None and rig.jaw[k] > 0.95 and "lower" in pose.teeth:
        tf = np.linalg.inv(pose.teeth["lower"])
        return tf[:3, :3] @ pose.skin[k] + tf[:3, 3] - head.vertices[k]
    return feature_point_position(rig, pose, fp) - feature_point_position(rig, jaw_only, fp)


@pytest.mark.parametrize("name", PROFILES)
def test_the_drawn_values_are_where_the_feature_points_are(rig, head, name):
    """Each drawn value is what its feature point does: the point's own motion along the FAP's axis
    is the drawn value times the FAPU (to 4 % and the smallest push a drawn value reports, with the
    couplings of COUPLED),
    a lip pushed by the other one included, so an expert reading the drawn column reads the face."""
    for what, values, _ in settings(profile(name).faps):
        pose, drawing = draw(rig, values)
        drawn = drawing.values
        jaw_only = deform(rig, {f: v for f, v in drawn.items() if f in (3, 14, 15)}, warn=False, limit=False)
        for fap in MEASURED:
            if not drawn.get(fap):
                continue
            fp = ZONES[fap].fp
            axis = np.asarray(FAPS[fap].axis)
            along = float(own_motion(rig, pose, jaw_only, fp) @ axis)
            expected = drawn[fap] * head.fapu0.unit(fap)
            for other in COUPLED.get(fap, ()):
                if drawn.get(other):
                    alone = deform(rig, {other: drawn[other]}, warn=False, limit=False)
                    expected += float((feature_point_position(rig, alone, fp) - head.point(fp)) @ axis)
            assert along == pytest.approx(expected, rel=0.04, abs=PUSH_SHOWN + 2e-5), (name, what, fap, along, expected)
