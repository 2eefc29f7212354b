"""The face artefacts of issue #12, each seen by a user at an archetype's range centres or ends,
measured where the eye saw them: the lips' contours, the skin under the lower lip and the lids,
the bridge of the nose, the teeth in a three-quarter view, and every FAP at its practical
extreme at once."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from fapreview.core.faps import FAPS
from fapreview.core.fapfile import read_fap
from fapreview.core.library import load_library
from fapreview.face.pose import deform, teeth_vertices
from face_helpers import face_normals, project, visible_triangles


@functools.lru_cache(maxsize=None)
def profile(name):
    return next(p for p in load_library().all_profiles() if p.name == name)


def settings(name):
    faps = profile(name).faps
    yield f"{name} centres", {f: int(round((lo + hi) / 2)) for f, (lo, hi) in faps.items()}
    yield f"{name} low ends", {f: int(lo) for f, (lo, _) in faps.items()}
    yield f"{name} high ends", {f: int(hi) for f, (_, hi) in faps.items()}


def arcs(head, key, sign):
    m = np.asarray(head.maps[key])
    idx = np.nonzero(m * sign > 0.5)[0]
    return idx[np.argsort(head.vertices[idx, 0])]


def flipped(head, rig, pose, region):
    """Visible triangles of ``region`` (a triangle mask) whose normal turned past 90 degrees,
    a millimetre square or more of them (smaller is under a pixel of a 512 px render)."""
    f = head.faces
    dots = (face_normals(f, pose.skin) * face_normals(f, head.vertices)).sum(1)
    bad = np.nonzero((dots < 0) & visible_triangles(head, rig) & region)[0]
    v = head.vertices
    area = 0.5 * np.linalg.norm(np.cross(v[f[bad, 1]] - v[f[bad, 0]], v[f[bad, 2]] - v[f[bad, 0]]), axis=1)
    return bad if area.sum() >= 1e-6 else bad[:0]


def skin_edges(head):
    """Edges of the skin outside the mouth's inside, with their neutral lengths."""
    f = head.faces
    e = np.unique(np.sort(np.r_[f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]], axis=1), axis=0)
    e = e[~(np.asarray(head.maps["mouth_interior"]) > 0)[e].any(1)]
    return e, np.linalg.norm(head.vertices[e[:, 1]] - head.vertices[e[:, 0]], axis=1)


def near(head, fps, radius):
    centre = head.vertices[head.faces].mean(1)
    return np.any([np.linalg.norm(centre - head.point(fp), axis=1) < radius for fp in fps], axis=0)


@pytest.mark.parametrize("name", ["anger-0", "anger-1"])
def test_anger_lips_keep_their_red_and_their_corners(rig, head, name):
    """AU23 pushes the outer contours towards the inner ones: the lips thin to a pressed line, the
    outer contour never passes the inner one anywhere along the mouth, and nothing folds at the
    mouth (it did: a V with torn corners)."""
    inner_up, inner_lo = arcs(head, "lip_contact", 1), arcs(head, "lip_contact", -1)
    outer_up, outer_lo = arcs(head, "lip_outer", 1), arcs(head, "lip_outer", -1)
    x = head.vertices[:, 0]
    reach = np.abs(x[inner_up]).max()
    mouth = near(head, ("2.2", "2.3", "2.4", "2.5", "8.3", "8.4"), 0.012)
    for label, values in settings(name):
        pose = deform(rig, values, warn=False)
        y = pose.skin[:, 1]
        for outer, inner, sign in ((outer_up, inner_up, 1), (outer_lo, inner_lo, -1)):
            outer = outer[np.abs(x[outer]) < reach]
            partner = inner[np.argmin(np.abs(x[inner][None, :] - x[outer][:, None]), axis=1)]
            assert (sign * (y[outer] - y[partner])).min() > 0.0005, label  # the red keeps 0.5 mm
        assert len(flipped(head, rig, pose, mouth)) == 0, label


def test_a_wide_jaw_keeps_the_lower_lip_in_one_piece(rig, head):
    """surprise-1 opens the jaw 600-1000 and drops the lower lip by up to 1613: the lower lip stays
    above the chin boss, no skin of the lower face folds or tears, and the lower teeth sit in
    their gums (tests/face/test_teeth.py)."""
    lower_face = np.asarray(head.maps["jaw"])[head.faces].mean(1) > 0.3
    e, length0 = skin_edges(head)
    corner = np.any([np.linalg.norm(head.vertices[e] - head.point(fp), axis=2).max(1) < 0.003
                     for fp in ("2.4", "2.5")], axis=0)  # the web at the lip corners opens with the mouth
    e, length0 = e[~corner], length0[~corner]
    for label, values in settings("surprise-1"):
        pose = deform(rig, values, warn=False)
        d0 = head.point("8.2")[1] - head.point("2.10")[1]
        d = pose.skin[head.points["8.2"].vertex, 1] - pose.skin[head.points["2.10"].vertex, 1]
        assert d > 0.4 * d0, label
        assert len(flipped(head, rig, pose, lower_face)) == 0, label
        stretch = np.linalg.norm(pose.skin[e[:, 1]] - pose.skin[e[:, 0]], axis=1) / np.maximum(length0, 0.004)
        assert stretch.max() < 3.0, label


def _dihedrals(head, v, pairs):
    n = face_normals(head.faces, v)
    return np.degrees(np.arccos(np.clip((n[pairs[:, 0]] * n[pairs[:, 1]]).sum(1), -1, 1)))


@pytest.fixture(scope="module")
def under_lids(head):
    """Pairs of neighbouring triangles on the skin between each lower lid and its cheek point."""
    f = head.faces
    edges: dict[tuple[int, int], list[int]] = {}
    for t, tri in enumerate(f):
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            edges.setdefault((min(a, b), max(a, b)), []).append(t)
    pairs = np.array([ts for ts in edges.values() if len(ts) == 2])
    centre = head.vertices[f].mean(1)
    region = np.zeros(len(f), bool)
    for low, cheek in (("3.3", "5.3"), ("3.4", "5.4")):
        p3, p5 = head.point(low), head.point(cheek)
        region |= ((np.abs(centre[:, 0] - p3[0]) < 0.012) & (centre[:, 1] < p3[1] - 0.0015)
                   & (centre[:, 1] > p5[1]) & (centre[:, 2] > p3[2] - 0.004))
    return pairs[region[pairs[:, 0]] & region[pairs[:, 1]]]


@pytest.mark.parametrize("name", ["joy-0", "joy-1", "disgust-0"])
def test_lifted_cheeks_leave_no_crease_under_the_lower_lids(rig, head, under_lids, name):
    """A crease is a sharp bend between neighbouring triangles: under the lids the neutral face
    bends by at most ~24 degrees; a lifted cheek rounds that skin into a bulge (it creased it by
    95-165 degrees, a dark line in every render)."""
    assert _dihedrals(head, head.vertices, under_lids).max() < 30
    for label, values in settings(name):
        pose = deform(rig, values, warn=False)
        assert _dihedrals(head, pose.skin, under_lids).max() < 80, label


def test_raising_the_upper_lids_leaves_the_bridge_of_the_nose(rig, head):
    """anger-1 raises the upper lids by 240-400: the raise stops beside the eyes' inner corners
    (it ran across the bridge of the nose as a seam)."""
    v = head.vertices
    bridge = np.nonzero((np.abs(v[:, 0]) < 0.004) & (np.abs(v[:, 1] - head.point("3.1")[1]) < 0.008)
                        & (v[:, 2] > 0.1))[0]
    assert len(bridge) > 5
    for label, values in settings("anger-1"):
        pose = deform(rig, {f: values[f] for f in (19, 20)}, warn=False)
        assert np.linalg.norm(pose.skin[bridge] - v[bridge], axis=1).max() < 5e-5, label


@pytest.mark.render
def test_three_quarter_view_sets_the_near_side_teeth_in_gums(service, rig, head):
    """In the three-quarter view of a wide-open mouth the near side's lower incisor and canine
    stand in pink gum (they hung over a black gap)."""
    from fapreview.face.render import RenderRequest

    values = dict(next(settings("surprise-1"))[1])
    pose = deform(rig, values, warn=False)
    lower = teeth_vertices(rig, pose, "lower").reshape(14, -1, 3)
    img = service.render(RenderRequest.of(values, size=512, view="three-quarter")).image.astype(int)
    for k in (1, 2):  # the left (near) lateral incisor and canine
        tooth = lower[k]
        neck = tooth[np.argmin(tooth[:, 1])]
        outward = np.array([neck[0], 0.0, neck[2] - head.teeth["lower"].vertices[:, 2].min()])
        below = neck + [0.0, 0.0006, 0.0] + 0.0012 * outward / np.linalg.norm(outward)  # on the gum
        c, r = project(head, below, "three-quarter", 512)
        rgb = img[r - 1:r + 2, c - 1:c + 2].reshape(-1, 3).mean(0)
        assert rgb[0] > 110 and rgb[0] > rgb[1] + 30, (k, rgb)  # gum pink, not the dark cavity


def all_at(k):
    """Every low-level FAP at the k-th end (0: minimum, 1: maximum) of its practical range (the
    unidirectional ones, which a .fap file may not make negative, left at 0 for the minimum)."""
    return {f: info.practical_range[k] for f, info in FAPS.items()
            if info.practical_range and not info.high_level and info.practical_range[k]
            and not (info.unidirectional and info.practical_range[k] < 0)}


@pytest.mark.parametrize("k", [0, 1])
def test_every_fap_at_its_practical_extreme_shows_a_whole_face_and_says_so(rig, head, tmp_path, k):
    """A .fap file with all 68 FAPs at their practical maxima (or minima): the eyeballs stay in
    their sockets, the teeth inside the face, nothing folds or tears, and every FAP drawn at less
    than asked is named (before: eyeballs out, a tear on the forehead, lips in ribbons, teeth
    outside the face, spikes at the nose and a lid, and no warning)."""
    from fapreview.core.fapfile import format_static
    from fapreview.face.quality import check_pose, safe_pose

    values = all_at(k)
    path = tmp_path / "extreme.fap"
    path.write_text(format_static("extreme", values))
    frame = {fap: int(v) for fap, v in read_fap(path).frames[0].values.items()}  # whole numbers
    assert len(frame) >= 55
    pose, notes = safe_pose(rig, frame)  # what the renderer draws
    assert check_pose(rig, pose) == ()
    for side, eye in head.eyes.items():
        centre = pose.eye_transforms[side][:3, :3] @ eye.centre + pose.eye_transforms[side][:3, 3]
        assert np.linalg.norm(centre - eye.centre) < 0.004, side
    warned = " ".join(notes)
    assert "together are past what this head can show" in warned
    for fap in (3, 27, 28, 31, 41, 61, 63):
        if frame.get(fap):
            assert f"FAP {fap} (" in warned, fap
