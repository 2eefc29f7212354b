"""The mouth's faults of issue #19, each measured where the expert saw it, on the face as the renderer
draws it (``drawn.draw``) at the archetypes' range centres: the lower lip's V, disgust's M, the teeth
(one flat block, a double row, a fence, slivers at the corners, the far side in three-quarter view)
and fear's lids."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from fapreview.core.library import load_library
from fapreview.core.profile import centre, round_half_away
from fapreview.face.drawn import draw
from fapreview.face.fill import fill_neighbours
from fapreview.face.regions import contact_arc


@functools.cache
def centres(name):
    p = next(p for p in load_library().all_profiles() if p.name == name)
    return {f: round_half_away(centre(r)) for f, r in p.faps.items()}


def turn_at_middle(head, skin, key, sign):
    """The angle (degrees, front view) between the two segments of a contact arc that meet at its
    middle vertex: 0 for a straight lip, large for a V."""
    arc = contact_arc(head, key, sign)
    assert arc is not None
    k = int(np.argmin(np.abs(head.vertices[arc, 0])))
    a, m, b = skin[arc[k - 1], :2], skin[arc[k], :2], skin[arc[k + 1], :2]
    u, w = m - a, b - m
    return math.degrees(math.acos(float(u @ w / (np.linalg.norm(u) * np.linalg.norm(w)))))


def asked_turn(head, values):
    """The bend at 2.3 of the lower lip that the FAPs ask (front view, degrees): the feature points
    2.9, 2.3 and 2.8 moved by their values (a lone 5 moving its neighbours, as ``fill.py`` reads
    it; the jaw carries the three alike)."""
    filled, _ = fill_neighbours(values)
    pts = [head.point(fp)[:2] + [0.0, filled.get(f, 0) * head.fapu0.unit(f) if f else 0.0]
           for fp, f in (("2.9", 11), ("2.3", 5), ("2.8", 10))]
    u, w = pts[1] - pts[0], pts[2] - pts[1]
    return math.degrees(math.acos(float(u @ w / (np.linalg.norm(u) * np.linalg.norm(w)))))


@pytest.mark.parametrize("name", ["fear-0", "fear-1", "surprise-0", "surprise-1", "joy-1"])
def test_no_v_at_the_lower_lips_middle(rig, head, name):
    """The lower lip's inner contour bends at its middle by at most 15 degrees more than its
    feature points ask (it made a V of 40-50 degrees: FAP 5 drawn without 10/11, or 10/11 cut back
    more than 5)."""
    assert turn_at_middle(head, head.vertices, "lip_contact", -1.0) < 10
    values = centres(name)
    pose, _ = draw(rig, values)
    turn = turn_at_middle(head, pose.skin, "lip_contact", -1.0)
    assert turn < asked_turn(head, values) + 15, (name, turn, asked_turn(head, values))


@pytest.mark.parametrize("name", ["disgust-0", "disgust-1", "anger-0", "anger-1"])
def test_the_upper_lip_is_no_m(rig, head, name):
    """A raised upper lip's middle (2.2) rises at least as far as the points beside it (2.6, 2.7),
    less half a millimetre (disgust-1 raised them 3 mm more than the middle, anger 2.6 mm: an M)."""
    pose, _ = draw(rig, centres(name))
    rise = {fp: pose.skin[head.points[fp].vertex, 1] - head.point(fp)[1] for fp in ("2.2", "2.6", "2.7")}
    assert rise["2.2"] >= (rise["2.6"] + rise["2.7"]) / 2 - 0.0005, (name, rise)


# ------------------------------------------------------------------------------------- renders
SIZE = 512


def luminance(img, col, rows):
    """Mean luminance (0-255) of a column's pixels over ``rows``, three pixels wide."""
    patch = img[rows[0]:rows[1], col - 1:col + 2].astype(float)
    return float((0.299 * patch[..., 0] + 0.587 * patch[..., 1] + 0.114 * patch[..., 2]).mean())


def render(service, values, view="front"):
    from fapreview.face.render import RenderRequest

    return service.render(RenderRequest.of(values, size=SIZE, view=view)).image


@pytest.mark.render
def test_clenched_teeth_show_the_bite(service, rig, head):
    """Teeth together behind parted lips read as two rows: just under the upper incisors' edge the
    lower teeth are in their shadow, darker than the upper tooth above and than the lower tooth
    further down (they were one flat white block)."""
    from face_helpers import project

    values = {4: -250, 8: -250, 9: -250, 5: -300, 10: -300, 11: -300}  # lips apart, jaw closed
    pose, drawing = draw(rig, values)
    assert not drawing.reduced
    tooth = head.teeth["upper"].vertices.reshape(14, -1, 3)[0]  # the left central incisor
    edge = tooth[np.argmin(tooth[:, 1] - 0.2 * tooth[:, 2])]
    col, row = project(head, edge, "front", SIZE)
    img = render(service, values)
    upper = luminance(img, col, (row - 7, row - 3))
    shadow = luminance(img, col, (row + 1, row + 5))
    lower = luminance(img, col, (row + 10, row + 15))
    assert shadow < 0.85 * upper and shadow < 0.9 * lower, (upper, shadow, lower)


def settings_of(name):
    """A library profile at the centres of its ranges and at both ends."""
    p = next(p for p in load_library().all_profiles() if p.name == name)
    return {"centres": centres(name), "low": {f: lo for f, (lo, _) in p.faps.items()},
            "high": {f: hi for f, (_, hi) in p.faps.items()}}


def incisor_edges(rig, pose, k):
    """The upper incisor ``k``'s cutting edge and the lower one's below it (posed, model space)."""
    from fapreview.face.pose import teeth_vertices

    up = teeth_vertices(rig, pose, "upper").reshape(14, -1, 3)[k]
    lo = teeth_vertices(rig, pose, "lower").reshape(14, -1, 3)[k]
    return up, lo, up[np.argmin(up[:, 1] - 0.2 * up[:, 2])], lo[np.argmax(lo[:, 1] + 0.2 * lo[:, 2])]


@pytest.mark.parametrize("name", ["neutral", "joy-0", "sadness-1"])
def test_the_lower_incisors_stand_behind_the_upper_ones_in_a_closed_bite(rig, name):
    """With the jaw closed (no FAP 3) the upper central incisors overlap the lower ones from the
    front: the lower cutting edge lies above the upper one (an overbite of at least 1 mm) and the
    lower crown, where the two overlap, at least 1 mm behind the upper crown's front face. (A
    geometric guard: the head of main held it too; its double row was the light, tested below.)"""
    values = {} if name == "neutral" else centres(name)
    assert not values.get(3)
    pose, _ = draw(rig, values)
    for k in (0, 7):  # the left and right central incisors
        up, lo, up_edge, lo_edge = incisor_edges(rig, pose, k)
        assert lo_edge[1] - up_edge[1] > 0.001, (name, k, lo_edge[1] - up_edge[1])
        overlap = lo[lo[:, 1] > up_edge[1]]
        front = up[up[:, 1] < up_edge[1] + 0.002][:, 2].max()
        assert front - overlap[:, 2].max() > 0.001, (name, k, front - overlap[:, 2].max())


@pytest.mark.render
@pytest.mark.parametrize("setting", ["centres", "low", "high"])
def test_a_smiles_lower_row_stands_behind_the_upper_one(service, rig, head, setting):
    """joy-1 shows both rows of teeth: the lower incisors, set back and in the upper lip's and
    teeth's shade, are darker than the upper ones (under 85 % of their luminance), so they read as
    behind them (the lower row was lit almost like the upper, 92-93 %, and stood in front of it:
    a double row)."""
    from face_helpers import project

    values = settings_of("joy-1")[setting]
    pose, _ = draw(rig, values)
    img = render(service, values)
    for k in (0, 7):
        _, _, up_edge, lo_edge = incisor_edges(rig, pose, k)
        cu, ru = project(head, up_edge, "front", SIZE)
        cl, rl = project(head, lo_edge, "front", SIZE)
        upper = luminance(img, cu, (ru - 9, ru - 3))
        lower = luminance(img, cl, (rl + 2, rl + 8))
        assert lower < 0.85 * upper, (setting, k, upper, lower)


@pytest.mark.render
def test_an_open_jaw_shows_no_fence_of_lower_teeth(service, rig, head):
    """surprise-1 opens the jaw wide (3 = 800): under the upper incisors' edge the opening shows
    the tongue and the lining with the lower teeth as a band at its bottom, at most a third of it
    tooth-coloured (the whole lower arch stood up in it as a tall fence, 48 %, like a denture)."""
    from face_helpers import project

    from fapreview.face.pose import teeth_vertices

    values = centres("surprise-1")
    pose, _ = draw(rig, values)
    img = render(service, values).astype(int)
    upper = teeth_vertices(rig, pose, "upper")
    edge_row = max(project(head, q, "front", SIZE)[1] for q in upper[upper[:, 1] < upper[:, 1].min() + 0.001])
    below = opening_mask(head, pose, SIZE)
    below[:edge_row + 2] = False
    tooth_coloured = (img.max(2) - img.min(2) < 40) & (img.min(2) > 90)
    assert below.sum() > 3000  # the mouth is wide open
    assert (tooth_coloured & below).sum() <= below.sum() / 3, ((tooth_coloured & below).sum(), below.sum())


def opening_mask(head, pose, size):
    """Pixels inside the lips' opening (the posed inner contour, front view), one pixel wider."""
    from PIL import Image, ImageDraw
    from scipy import ndimage

    from face_helpers import project

    up, lo = contact_arc(head, "lip_contact", 1.0), contact_arc(head, "lip_contact", -1.0)
    ring = [*pose.skin[up], *pose.skin[lo][::-1]]
    im = Image.new("L", (size, size), 0)
    ImageDraw.Draw(im).polygon([project(head, p, "front", size) for p in ring], fill=1)
    return ndimage.binary_dilation(np.asarray(im) > 0, iterations=1)


def mouth_box(head, pose, size):
    """The pixel box (col0, col1, row0, row1) of the posed mouth: from corner to corner (8.4-8.3)
    and from the upper lip's outer contour down to the lower one's (8.1, 8.2), 1.5 mm wider."""
    from face_helpers import project

    p = {fp: pose.skin[head.points[fp].vertex] for fp in ("8.1", "8.2", "8.3", "8.4")}
    a = project(head, np.array([p["8.4"][0] - 0.0015, p["8.1"][1] + 0.0015, p["8.1"][2]]), "front", size)
    b = project(head, np.array([p["8.3"][0] + 0.0015, min(p["8.2"][1], p["8.3"][1], p["8.4"][1]) - 0.0015,
                                p["8.1"][2]]), "front", size)
    return a[0], b[0] + 1, a[1], b[1] + 1


def enamel(img):
    """Pixels that look like lit enamel (light, nearly grey)."""
    a = img.astype(int)
    return (a.min(2) > 150) & (a.max(2) - a.min(2) < 28)


@pytest.mark.render
@pytest.mark.parametrize("name", ["sadness-1", "sadness-1 low", "depressed fear0+sadness1"])
def test_no_tooth_slivers_at_the_lip_corners(service, rig, head, name):
    """No lit tooth shows outside the lips' opening, or through a slit of it under 2 mm (white
    slivers showed towards both corners in sadness-1 and in depressed's fear0+sadness1, where the
    lips part by 1.4-1.6 mm)."""
    from fapreview.core.generate import Options, Request, generate
    from fapreview.core.lexicon import load_lexicon

    if name.startswith("depressed"):
        c = next(c for c in generate(Request("depressed", options=Options(samples=0)), load_lexicon(),
                                     load_library()).candidates if c.id.endswith("fear0+sadness1"))
        values = {f: round_half_away(centre(r)) for f, r in c.faps.items()}
    elif name.endswith("low"):
        p = next(p for p in load_library().all_profiles() if p.name == name.split()[0])
        values = {f: lo for f, (lo, _) in p.faps.items()}
    else:
        values = centres(name)
    pose, _ = draw(rig, values)
    lit = enamel(render(service, values))
    c0, c1, r0, r1 = mouth_box(head, pose, SIZE)
    assert (lit & slit_mask(head, pose, SIZE))[r0:r1, c0:c1].sum() == 0, name


def slit_mask(head, pose, size):
    """Pixels outside the lips' opening, or in it where it is less than 2 mm high (a slit: the
    teeth behind it are in shadow)."""
    from fapreview.face.mouthlight import opening

    from face_helpers import project

    up = contact_arc(head, "lip_contact", 1.0)
    assert up is not None
    cols = np.array([project(head, p, "front", size)[0] for p in pose.skin[up]])
    order = np.argsort(cols)
    x_of_col = np.interp(np.arange(size), cols[order], head.vertices[up[order], 0])
    narrow = opening(head, pose.skin, x_of_col) < 0.002
    return ~opening_mask(head, pose, size) | narrow[None, :]


@pytest.mark.render
def test_the_far_teeth_show_in_three_quarter_view(service, rig, head):
    """In the three-quarter view of surprise-1's open mouth the far side's arch unfolds: its
    canine and first premolar show left of its lateral incisor (they stood behind it: half the
    arch was missing and the far corner an empty void), each lit where it shows."""
    from face_helpers import project

    from fapreview.face.pose import teeth_vertices

    values = centres("surprise-1")
    pose, _ = draw(rig, values)
    upper = teeth_vertices(rig, pose, "upper").reshape(14, -1, 3)
    img = render(service, values, "three-quarter")
    left = {}
    for k in (8, 9, 10):  # the right (far) lateral incisor, canine and first premolar
        tooth = upper[k]
        crown = tooth[tooth[:, 1] < tooth[:, 1].min() + 0.4 * np.ptp(tooth[:, 1])]
        at = np.array([project(head, q, "three-quarter", SIZE) for q in crown])
        left[k] = at[np.argmin(at[:, 0])]
    assert left[9][0] <= left[8][0] - 2 and left[10][0] <= left[8][0] - 3, left
    for k in (9, 10):
        col, row = left[k]
        rgb = img[row - 1:row + 2, col + 1:col + 3].reshape(-1, 3).astype(int).mean(0)
        assert rgb.min() > 120 and rgb.max() - rgb.min() < 50, (k, rgb)


@pytest.mark.render
def test_fear_lids_show_the_white_of_the_eye(service, rig, head):
    """fear-0 opens the lids wide (the paper's values): the sclera round the iris is white, brighter
    than the skin beside the eye (it was a grey ring, darker than the skin, and read as a hole)."""
    from face_helpers import project

    values = centres("fear-0")
    img = render(service, values).astype(float)
    lum = 0.299 * img[..., 0] + 0.587 * img[..., 1] + 0.114 * img[..., 2]
    col, row = project(head, head.point("3.5"), "front", SIZE)  # the lids do not turn the eye
    canthus, _ = project(head, head.point("3.7"), "front", SIZE)
    white = float(lum[row, col:canthus].max())  # across the white, from the iris to the corner
    beside = float(lum[row - 1:row + 2, canthus + 5:canthus + 9].mean())
    assert white > 1.15 * beside, (white, beside)
