"""The mesh check: what in a pose would make an expert reject a face for the wrong reason.

Why a check of its own: every artefact a reviewer has reported (lips crossing into a V, a lower lip
torn to the chin, an eyeball out of its socket, a tooth through the cheek, a spike at the nose) is
visible in the deformed vertices before anything is drawn, so a pose can be judged in a
millisecond without OpenGL; the renderer runs :func:`check_pose` on every render and says what it
found, and ``fapreview mesh check`` (``checkrun.py``) runs it over every archetype, every lexicon
word and every FAP alone. Each kind of fault has one bound, named here, so the numbers a reviewer
reads in a report are the ones the tests use.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType

import numpy as np
from scipy.spatial import cKDTree

from .mesh import Head
from .pose import TEETH_SHOW_GAP, Pose, deform
from .rig import Rig

#: A visible triangle whose normal turned by more than 90 degrees from its neutral direction is
#: flipped (folded skin, or a tear once the renderer culls its back face) ...
FLIP_DOT = 0.0
#: ... and flipped triangles are a fault once their neutral area adds up to this (m^2): 1.5 mm^2 is
#: under 8 pixels of a 512 px render (0.44 mm a pixel); the hair-thin triangles at the canthi fold
#: that much when a lid closes fully.
FLIP_AREA = 1.5e-6
#: An edge longer than this many times its neutral length is torn skin (a ribbon, a spike); edges
#: shorter than STRETCH_FLOOR count as that long (the hairline edges at the lip and lid corners,
#: a fraction of a millimetre, lengthen many times whenever the mouth or an eye opens, and should).
STRETCH_BOUND = 3.0
STRETCH_FLOOR = 0.004
#: Edges with both ends this near an inner lip corner (metres) are not counted: see _corner_web.
CORNER_WEB = 0.003
#: Arcs (lips, lids) may overlap by this much (metres) before they count as crossing.
CROSS_TOLERANCE = 2e-5
#: How far (metres) a lid margin may stand off its eyeball before the eye reads as out of its
#: socket, and how far skin may sink into the ball.
EYE_GAP = 0.003
EYE_DEPTH = 0.0005
#: How far (metres) an eyeball's centre may move in its socket (thrust_l/r_eyeball, 27/28): the
#: ball sits in fat and muscle and moves a little; further, the eye reads as sunken or bulging.
EYE_SHIFT = 0.002
#: A tooth vertex this far (metres) outside the skin, with the skin nearest to it not the mouth's
#: own, is outside the face.
TOOTH_OUTSIDE = 0.0005


@dataclass(frozen=True)
class Fault:
    """One kind of fault in a pose: ``kind``, how many places show it, how bad the worst is
    (``worst``, in the kind's own measure) and the feature point nearest to the worst place."""

    kind: str
    count: int
    worst: float
    near: str
    #: the skin vertices where it is (for :mod:`fapreview.face.drawn`, which reduces the FAPs that
    #: move them); empty for faults of the rigid parts alone
    vertices: tuple[int, ...] = field(default=(), compare=False, repr=False)

    def describe(self) -> str:
        unit = KIND_UNITS.get(self.kind, "")
        return f"{self.kind} ({self.count} at most {self.worst:.3g}{unit}, near {self.near})"


#: How each kind's ``worst`` is measured.
KIND_UNITS = {"flipped triangles": " (normal dot)", "stretched edges": "x neutral length",
              "lips crossing": " mm", "lip rolled inside out": " mm", "lids crossing": " mm",
              "eyeball out of its socket": " mm", "iris outside the eye opening": " mm",
              "teeth outside the face": " mm", "background through the face": " px"}


@dataclass(frozen=True, eq=False)
class Checker:
    """What :func:`check_pose` needs of a head, computed once: the visible triangles and their
    neutral normals, the edges and their neutral lengths, the arcs, the eye and mouth regions."""

    rig: Rig
    visible: np.ndarray  # (m,) bool
    normals0: np.ndarray  # (m, 3)
    area0: np.ndarray  # (m,) neutral areas
    edges: np.ndarray  # (e, 2)
    length0: np.ndarray  # (e,)
    lip_rows: Mapping[str, tuple[np.ndarray, np.ndarray, np.ndarray]]  # name -> (a, b, floor)
    eye_rims: Mapping[str, np.ndarray]  # side -> lid-margin vertices
    mouth: np.ndarray  # (n,) bool: skin a tooth may be next to
    point_names: tuple[str, ...]
    point_vertices: np.ndarray
    mouth_skin: np.ndarray  # skin vertices near the mouth (the teeth's check)
    teeth_trees: Mapping[str, tuple[cKDTree, np.ndarray]]


def face_normals(faces: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(m, 3) unit normals of the triangles ``faces`` over vertices ``v``."""
    n = np.cross(v[faces[:, 1]] - v[faces[:, 0]], v[faces[:, 2]] - v[faces[:, 0]])
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-15)


@functools.lru_cache(maxsize=4)
def checker(rig: Rig) -> Checker:
    head = rig.head
    f = head.faces
    hidden = np.asarray(head.maps.get("mouth_interior", np.zeros(head.n_vertices)))[f].max(1) > 0
    centre = head.vertices[f].mean(1)
    for side, eye in head.eyes.items():
        hidden |= np.linalg.norm(centre - eye.centre, axis=1) < rig.eye_guard[side].radius + 0.0005
    edges = np.unique(np.sort(np.r_[f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]], axis=1), axis=0)
    interior = np.asarray(head.maps.get("mouth_interior", np.zeros(head.n_vertices))) > 0
    edges = edges[~_corner_web(head, edges) & ~interior[edges].any(1)]  # as the triangles: not the mouth's inside
    length0 = np.linalg.norm(head.vertices[edges[:, 1]] - head.vertices[edges[:, 0]], axis=1)
    named = [(k, p.vertex) for k, p in head.points.items() if p.vertex is not None]
    mouth = _mouth_region(head)
    v = head.vertices
    area = 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)
    return Checker(rig, ~hidden, face_normals(f, head.vertices), area, edges, length0,
                   MappingProxyType(_lip_rows(rig)), MappingProxyType(_eye_rims(head)), mouth,
                   tuple(k for k, _ in named), np.array([v for _, v in named]), _mouth_skin(head), MappingProxyType(_teeth_trees(head)))


def _corner_web(head: Head, edges: np.ndarray) -> np.ndarray:
    """Edges of the web at the inner lip corners (both ends within CORNER_WEB of 2.4 or 2.5):
    they span the opening between the lips and lengthen as far as the mouth opens."""
    web = np.zeros(len(edges), bool)
    for fp in ("2.4", "2.5"):
        if fp in head.points:
            near = np.linalg.norm(head.vertices - head.point(fp), axis=1) < CORNER_WEB
            web |= near[edges].all(1)
    return web


def _lip_rows(rig: Rig) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Pairs of arcs that must keep their order: the guards' arcs (upper lip over lower lip, each
    lip's outer contour outside its inner one, upper lid over lower lid), each with the gap its
    guard keeps (negative where the neutral face already overlaps)."""
    rows = {}
    for g in rig.order_guards:
        rows[g.name] = (g.upper, g.lower, g.gap)
    return rows


def _eye_rims(head: Head) -> dict[str, np.ndarray]:
    out = {}
    for side in head.eyes:
        key = f"lid_margin_{side}"
        if key in head.maps:
            out[side] = np.nonzero(np.abs(np.asarray(head.maps[key])) > 0.5)[0]
    return out


def _mouth_region(head: Head) -> np.ndarray:
    """Skin a tooth may lie next to: the mouth's interior and the lips' rims (within 3.5 mm of
    the inner contour, whose normals turn inwards round the rim)."""
    interior = np.asarray(head.maps.get("mouth_interior", np.zeros(head.n_vertices))) > 0
    if "lip_contact" in head.maps:
        rim = np.nonzero(np.abs(np.asarray(head.maps["lip_contact"])) > 0.5)[0]
        d = np.linalg.norm(head.vertices[:, None, :] - head.vertices[rim][None, :, :], axis=2).min(1)
        interior |= d < 0.0035
    return interior


def check_pose(rig: Rig, pose: Pose) -> tuple[Fault, ...]:
    """Every fault of a pose (empty: nothing an expert would take for an artefact), judged in the
    head's own frame (a turned head is not a fault)."""
    ck = checker(rig)
    pose = _in_head_frame(pose)
    out = [_flips(ck, pose), _stretch(ck, pose), *_crossings(ck, pose), *_eyes(ck, pose), _teeth(ck, pose)]
    return tuple(f for f in out if f is not None)


def _in_head_frame(pose: Pose) -> Pose:
    h = pose.head_transform
    if np.allclose(h, np.eye(4)):
        return pose
    inv = np.linalg.inv(h)

    def back(p: np.ndarray) -> np.ndarray:
        return p @ inv[:3, :3].T + inv[:3, 3]

    fn = None if pose.face_normals is None else pose.face_normals @ inv[:3, :3].T
    return replace(pose, skin=back(pose.skin), normals=pose.normals @ inv[:3, :3].T, face_normals=fn,
                   eyes={k: back(e) for k, e in pose.eyes.items()},
                   teeth={k: inv @ t for k, t in pose.teeth.items()},
                   tongue=None if pose.tongue is None else back(pose.tongue), head_transform=np.eye(4),
                   eye_transforms={k: inv @ t for k, t in pose.eye_transforms.items()})


def check_values(rig: Rig, values: Mapping[int, int], limit: bool = True) -> tuple[Fault, ...]:
    """The faults of the pose of ``values`` (``limit`` as :func:`~fapreview.face.pose.deform`)."""
    return check_pose(rig, deform(rig, values, warn=False, limit=limit))


def _near(ck: Checker, where: np.ndarray) -> str:
    """The feature point nearest a place on the neutral face."""
    d = np.linalg.norm(ck.rig.head.vertices[ck.point_vertices] - where, axis=1)
    return ck.point_names[int(np.argmin(d))]


def _flips(ck: Checker, pose: Pose) -> Fault | None:
    f = ck.rig.head.faces
    fn = pose.face_normals if pose.face_normals is not None else face_normals(f, pose.skin)
    dots = np.einsum("ij,ij->i", fn, ck.normals0)  # the sign is all a flip needs
    bad = np.nonzero((dots < FLIP_DOT) & ck.visible)[0]
    if not len(bad) or ck.area0[bad].sum() < FLIP_AREA:
        return None
    dots = dots / np.maximum(np.linalg.norm(fn, axis=1), 1e-30)
    k = bad[np.argmin(dots[bad])]
    return Fault("flipped triangles", len(bad), float(dots[k]), _near(ck, ck.rig.head.vertices[f[k]].mean(0)),
                 _where(f[bad]))


def _stretch(ck: Checker, pose: Pose) -> Fault | None:
    e = ck.edges
    ratio = np.linalg.norm(pose.skin[e[:, 1]] - pose.skin[e[:, 0]], axis=1) / np.maximum(ck.length0, STRETCH_FLOOR)
    bad = np.nonzero(ratio > STRETCH_BOUND)[0]
    if not len(bad):
        return None
    k = bad[np.argmax(ratio[bad])]
    return Fault("stretched edges", len(bad), float(ratio[k]), _near(ck, ck.rig.head.vertices[e[k, 0]]),
                 _where(e[bad]))


def _crossings(ck: Checker, pose: Pose) -> list[Fault]:
    out = []
    for name, (a, b, floor) in ck.lip_rows.items():
        over = pose.skin[b, 1] - pose.skin[a, 1] + floor
        bad = np.nonzero(over > CROSS_TOLERANCE)[0]
        if len(bad):
            k = bad[np.argmax(over[bad])]
            kind = ("lips crossing" if name == "lips" else
                    "lip rolled inside out" if name.startswith("vermilion") else "lids crossing")
            out.append(Fault(kind, len(bad), float(over[k] * 1000), _near(ck, ck.rig.head.vertices[a[k]]),
                             _where(np.r_[a[bad], b[bad]])))
    return out


def _eyes(ck: Checker, pose: Pose) -> list[Fault]:
    """Each eyeball must stay in its socket (its lid margins neither inside the ball nor standing
    off it) and its iris inside the lids' opening as seen from the front."""
    out = []
    head = ck.rig.head
    for side, rim in ck.eye_rims.items():
        eye = head.eyes[side]
        tf = pose.eye_transforms.get(side, np.eye(4))
        centre = tf[:3, :3] @ eye.centre + tf[:3, 3]
        r0 = np.linalg.norm(head.vertices[rim] - eye.centre, axis=1)
        r = np.linalg.norm(pose.skin[rim] - centre, axis=1)
        off = np.maximum(r - np.maximum(r0, eye.radius) - EYE_GAP, np.minimum(r0, eye.radius) - EYE_DEPTH - r)
        # a ball pushed in or out of its socket (27/28) further than EYE_SHIFT: sunken or staring
        shift = float(np.linalg.norm(centre - eye.centre)) - EYE_SHIFT
        off = np.maximum(off, shift)
        bad = np.nonzero(off > 0)[0]
        if len(bad):
            k = bad[np.argmax(off[bad])]
            out.append(Fault("eyeball out of its socket", len(bad), float(off[k] * 1000),
                             "3.5" if side == "left" else "3.6", _where(rim[bad])))
        fault = _iris(ck, pose, side, rim)
        if fault is not None:
            out.append(fault)
    return out


def _iris(ck: Checker, pose: Pose, side: str, rim: np.ndarray) -> Fault | None:
    """The pupil point outside the lid opening's outline (x-y, front view)."""
    fp = "3.5" if side == "left" else "3.6"
    head = ck.rig.head
    if fp not in head.points:
        return None
    eye = head.eyes[side]
    j = int(np.argmin(np.linalg.norm(eye.vertices - head.point(fp), axis=1)))
    p = pose.eyes[side][j]
    x, y = head.vertices[rim, 0], head.vertices[rim, 1]  # the neutral opening: lids may close
    margin = np.asarray(head.maps[f"lid_margin_{side}"])[rim]
    lo_x, hi_x = x.min(), x.max()
    outside = max(lo_x - p[0], p[0] - hi_x, 0.0)
    if outside <= 0:
        up = margin > 0
        y_top = np.interp(p[0], *_sorted(x[up], y[up]))
        y_bot = np.interp(p[0], *_sorted(x[~up], y[~up]))
        outside = max(p[1] - y_top, y_bot - p[1], 0.0)
    if p[2] < eye.centre[2]:
        outside = max(outside, 0.01)  # the pupil turned to the back of the ball
    if outside <= 0:
        return None
    return Fault("iris outside the eye opening", 1, float(outside * 1000), fp, _where(rim))


def _sorted(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    o = np.argsort(x)
    return x[o], y[o]


def _teeth(ck: Checker, pose: Pose) -> Fault | None:
    """Teeth outside the face: a tooth vertex on the air side of the outer skin near the mouth
    (only while the renderer shows the teeth: the lips parted). Searched from the skin's side,
    in each arch's own frame, where the arch's search tree never changes."""
    head = ck.rig.head
    if not pose.teeth or pose.mouth_open <= TEETH_SHOW_GAP:
        return None
    outer = ck.mouth_skin[~ck.mouth[ck.mouth_skin]]
    worst, count, where = 0.0, 0, ""
    touched: list[np.ndarray] = []
    for name, tf in pose.teeth.items():
        tree, points = ck.teeth_trees[name]
        local = (pose.skin[outer] - tf[:3, 3]) @ tf[:3, :3]
        dist, j = tree.query(local, distance_upper_bound=0.005)
        hit = np.isfinite(dist)
        if not hit.any():
            continue
        tooth = points[j[hit]] @ tf[:3, :3].T + tf[:3, 3]
        d = ((tooth - pose.skin[outer[hit]]) * pose.normals[outer[hit]]).sum(1)
        bad = d > TOOTH_OUTSIDE
        if bad.any():
            touched.append(outer[hit][bad])
            count += int(bad.sum())
            k = int(np.argmax(d))
            if d[k] * 1000 > worst:
                worst, where = float(d[k] * 1000), _near(ck, head.vertices[outer[hit][k]])
    return Fault("teeth outside the face", count, worst, where, _where(*touched)) if count else None


def _where(*indices: np.ndarray) -> tuple[int, ...]:
    """The distinct skin vertices of a fault, sorted."""
    if not indices:
        return ()
    return tuple(int(i) for i in np.unique(np.concatenate([np.ravel(i) for i in indices])))


def _teeth_trees(head: Head) -> dict[str, tuple[cKDTree, np.ndarray]]:
    return {name: (cKDTree(arch.vertices), arch.vertices) for name, arch in head.teeth.items()}


def _mouth_skin(head: Head) -> np.ndarray:
    """The skin within 5 cm of the mouth: all that a tooth can come near."""
    if "2.2" not in head.points:
        return np.arange(head.n_vertices)
    return np.nonzero(np.linalg.norm(head.vertices - head.point("2.2"), axis=1) < 0.05)[0]
