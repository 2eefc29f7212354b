"""FAP values to a deformed head: the hot path of every render.

The skin FAPs are one sparse product with the rig's matrix (``rig.py``); then the rigid parts
turn: the jaw about its joint (open_jaw, blended by the jaw map), each eyeball about its centre
(23-26), the whole head about 7.1 (48-50, blended into the neck). The guards (``guards.py``) run
between the jaw and the head rotation, on the face as the FAPs shaped it.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from ..core.faps import ANGLE_UNIT, FAPS
from ..core.values import FapValues, as_dict, check_values
from .errors import FaceWarning
from .guards import keep_outside_eyes
from .limits import Clamp, effective_values
from .mesh import Head
from .rig import Rig
from .rotations import about, jaw_angle, rot_x, rot_y, rot_z
from .tongue import pose_tongue
from .zones import HEAD_ROTATIONS, JAW_ROTATION, JAW_TRANSLATIONS


@dataclass(frozen=True, eq=False)
class Pose:
    """A deformed head: skin vertices and normals, eyeball vertices, and how far the skin moved
    before the head rotation (for heat maps)."""

    skin: np.ndarray  # (n, 3)
    normals: np.ndarray  # (n, 3)
    eyes: Mapping[str, np.ndarray]
    local_displacement: np.ndarray  # (n,) metres
    #: rigid 4x4 transforms of the head's teeth ("upper": the head's rotation; "lower": jaw
    #: translation, jaw rotation, then the head's rotation); empty for a head without teeth
    teeth: Mapping[str, np.ndarray] = field(default_factory=lambda: MappingProxyType({}))
    #: how far the inner lip contour is open beyond the neutral face (metres, the largest gap
    #: in height between paired upper and lower contact-arc vertices, before the head rotation); 0 if
    #: the head has no contact arcs
    mouth_open: float = 0.0
    #: the tongue's vertices (bent by FAPs 43-47, turned with the jaw); None without a tongue
    tongue: np.ndarray | None = None
    #: rigid 4x4 transform of each eyeball (its turn, its thrust, then the head's rotation)
    eye_transforms: Mapping[str, np.ndarray] = field(default_factory=lambda: MappingProxyType({}))
    #: the FAPs drawn at other values than asked because the head cannot show them (``limits.py``)
    clamps: tuple[Clamp, ...] = ()
    #: (m, 3) the triangles' normals, unnormalised (their length is twice their area)
    face_normals: np.ndarray | None = None
    #: the values the pose was drawn with (as asked, except where ``clamps`` says otherwise)
    drawn: Mapping[int, int] = field(default_factory=lambda: MappingProxyType({}))
    #: the head's rotation about 7.1 (48-50) as a 4x4 transform
    head_transform: np.ndarray = field(default_factory=lambda: np.eye(4))
    #: feature point -> how far (metres, (3,)) the guards moved it off where its FAPs put it (one
    #: lip pushing the other, a lid kept off its eyeball); only points the guards moved
    guard_shift: Mapping[str, np.ndarray] = field(default_factory=lambda: MappingProxyType({}))


def deform(rig: Rig, values: FapValues, *, warn: bool = True, limit: bool = True) -> Pose:
    """Apply FAP values to the head: skin FAPs (one sparse product), then jaw, eyes, head.

    FAPs the head cannot show are skipped with a :class:`FaceWarning` naming them (``warn``);
    absurd values raise :class:`~fapreview.core.errors.FapValueError`. Values that would turn a
    lip inside out or fold one feature into another are drawn at what the head can show
    (``limit``; :func:`~fapreview.face.limits.effective_values`) and named in ``Pose.clamps``
    (and in a warning). What the renderer draws is :func:`fapreview.face.drawn.draw`'s pose,
    which also reduces FAPs that fold the skin together.
    """
    head = rig.head
    asked = as_dict(values)
    problems = check_values(asked)
    vals, clamps = effective_values(rig, asked) if limit else (asked, ())
    if warn:
        _warn(rig, asked, problems + [c.describe() for c in clamps])
    skin = head.vertices + (rig.weights @ (_column_values(rig, vals) * rig.units)).reshape(-1, 3)
    skin, jaw_tf = _open_jaw(rig, vals, skin)
    before = skin[rig.point_vertices].copy()
    # the upper lip stays over the lower one, each lip's outer contour outside its inner one, each
    # upper lid over its lower lid (twice: one guard's correction can undo another's)
    for _ in range(2):
        for og in rig.order_guards:
            og.apply(skin, head.vertices)
    keep_outside_eyes(skin, head, rig.eye_guard)
    shifted = skin[rig.point_vertices] - before
    guard_shift = {name: shifted[k] for k, name in enumerate(rig.point_names)
                   if np.abs(shifted[k]).max() > 1e-6}
    local = np.linalg.norm(skin - head.vertices, axis=1)
    mouth_open = _mouth_open(rig, skin)
    eye_tfs = _eye_transforms(head, vals)
    eyes = {side: eye.vertices @ eye_tfs[side][:3, :3].T + eye_tfs[side][:3, 3] for side, eye in head.eyes.items()}
    skin, eyes, head_tf = _turn_head(rig, vals, skin, eyes)
    teeth = {}
    if "upper" in head.teeth:
        teeth["upper"] = head_tf
    if "lower" in head.teeth:
        teeth["lower"] = head_tf @ jaw_tf
    tongue = None
    if rig.tongue is not None and head.tongue is not None and "lower" in teeth:
        bent = pose_tongue(head.tongue.vertices, rig.tongue, vals, {f: head.fapu0.unit(f) for f in (43, 44, 45, 46)})
        tongue = bent @ teeth["lower"][:3, :3].T + teeth["lower"][:3, 3]
    normals, face_normals = _normals_and_faces(rig, skin)
    return Pose(skin=skin, normals=normals, face_normals=face_normals, eyes=MappingProxyType(eyes),
                local_displacement=local, teeth=MappingProxyType(teeth), mouth_open=mouth_open,
                tongue=tongue, eye_transforms=MappingProxyType({k: head_tf @ t for k, t in eye_tfs.items()}),
                clamps=clamps, drawn=MappingProxyType(dict(vals)), head_transform=head_tf,
                guard_shift=MappingProxyType(guard_shift))


def _warn(rig: Rig, vals: dict[int, int], problems: list[str]) -> None:
    """Say (to whoever called :func:`deform`) what the pose will not show as asked."""
    for msg in problems:
        warnings.warn(msg, FaceWarning, stacklevel=3)
    missing = {f: r for f, r in rig.unsupported.items() if vals.get(f)}
    if missing:
        warnings.warn("not shown by this head: " + "; ".join(f"FAP {f} ({FAPS[f].name}): {r}"
                                                               for f, r in sorted(missing.items())),
                      FaceWarning, stacklevel=3)


def _column_values(rig: Rig, vals: dict[int, int]) -> np.ndarray:
    """The FAP values laid out as the rig's columns (a negative value in its own zone's column,
    the part of a value beyond its knee in its excess zone's column)."""
    s = np.zeros(len(rig.columns))
    for fap, value in vals.items():
        j = rig.column_of.get(fap)
        if j is None:
            continue
        if value < 0 and fap in rig.negative_column_of:
            j = rig.negative_column_of[fap]
        elif fap in rig.excess_column_of and value > rig.excess_column_of[fap][1]:
            jx, knee = rig.excess_column_of[fap]
            s[jx] = value - knee
            value = knee
        s[j] = value
    return s


def _open_jaw(rig: Rig, vals: dict[int, int], skin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The skin with the jaw turned by open_jaw, and the lower teeth's transform (translations,
    then the rotation)."""
    head = rig.head
    jaw_tf = np.eye(4)
    if rig.jaw is None:
        return skin, jaw_tf
    for fap in JAW_TRANSLATIONS:
        if vals.get(fap):
            jaw_tf[:3, 3] += vals[fap] * head.fapu0.unit(fap) * np.asarray(FAPS[fap].axis, float)
    open_jaw = vals.get(JAW_ROTATION, 0)
    if open_jaw:
        theta = jaw_angle(head, open_jaw * head.fapu0.unit(JAW_ROTATION))
        joint = head.pivots["jaw"]
        moved = (skin - joint) @ rot_x(theta).T + joint
        skin = skin + rig.jaw[:, None] * (moved - skin)
        jaw_tf = about(rot_x(theta), joint) @ jaw_tf
    return skin, jaw_tf


#: The teeth are drawn once the inner lip contour opens this far (metres) beyond the neutral face
#: (the renderer draws them from here; the mesh check looks at them from here). Through a slit of
#: less (sadness presses the lips but parts them by a millimetre in places) the teeth showed as
#: white slivers along the lips; a real mouth shows only shadow there.
TEETH_SHOW_GAP = 0.0015


def _mouth_open(rig: Rig, skin: np.ndarray) -> float:
    """How far the lips' contact arcs are apart beyond the neutral face (0 without them)."""
    mouth_open = 0.0
    head = rig.head
    for og in rig.order_guards:
        if og.name == "lips":
            d = skin[og.upper] - skin[og.lower]
            d0 = head.vertices[og.upper] - head.vertices[og.lower]
            mouth_open = max(0.0, float(np.max(d[:, 1] - d0[:, 1])))
    return mouth_open


def _eye_transforms(head: Head, vals: dict[int, int]) -> dict[str, np.ndarray]:
    """Each eyeball's 4x4 transform: turned about its centre (yaw, pitch), then thrust forward."""
    out: dict[str, np.ndarray] = {}
    for side, eye in head.eyes.items():
        yaw = vals.get(23 if side == "left" else 24, 0) * ANGLE_UNIT
        pitch = vals.get(25 if side == "left" else 26, 0) * ANGLE_UNIT
        thrust = vals.get(27 if side == "left" else 28, 0) * head.fapu0.unit(27)
        tf = about(rot_y(yaw) @ rot_x(pitch), eye.centre)
        tf[2, 3] += thrust
        out[side] = tf
    return out


def _turn_head(rig: Rig, vals: dict[int, int], skin: np.ndarray, eyes: dict[str, np.ndarray]
               ) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray]:
    """Skin, eyes and the head's 4x4 transform after the head rotation about 7.1."""
    head = rig.head
    angles = {name: vals.get(f, 0) * ANGLE_UNIT for f, name in HEAD_ROTATIONS.items()}
    if not (any(angles.values()) and "7.1" in head.pivots):
        return skin, eyes, np.eye(4)
    r = rot_y(angles["yaw"]) @ rot_x(angles["pitch"]) @ rot_z(angles["roll"])
    c = head.pivots["7.1"]
    moved = (skin - c) @ r.T + c
    skin = skin + rig.head_weight[:, None] * (moved - skin)
    eyes = {k: (e - c) @ r.T + c for k, e in eyes.items()}
    return skin, eyes, about(r, c)


def _normals_and_faces(rig: Rig, skin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vertex normals and the faces' (unnormalised, area-weighted) normals."""
    a = rig.edge_matrices[0] @ skin
    b = rig.edge_matrices[1] @ skin
    fn = np.empty_like(a)
    fn[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    fn[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    fn[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    n = rig.normal_matrix @ fn
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12), fn


# ---------------------------------------------------------------------------------- queries
def teeth_vertices(rig: Rig, pose: Pose, name: str) -> np.ndarray:
    """Where an arch's vertices are in a pose ("upper" or "lower")."""
    tf = pose.teeth[name]
    return rig.head.teeth[name].vertices @ tf[:3, :3].T + tf[:3, 3]


def feature_point_position(rig: Rig, pose: Pose, name: str) -> np.ndarray:
    """Where a skin feature point is in a pose (pupils: where the eyeball took it; 6.x: where
    the tongue took it)."""
    fp = rig.head.points[name]
    if fp.vertex is not None:
        return pose.skin[fp.vertex]
    if fp.mesh == "tongue" and pose.tongue is not None and rig.head.tongue is not None:
        j = int(np.argmin(np.linalg.norm(rig.head.tongue.vertices - np.asarray(fp.position), axis=1)))
        return pose.tongue[j]
    if fp.mesh and fp.mesh.startswith("eye_"):
        side = fp.mesh[4:]
        eye = rig.head.eyes[side]
        j = int(np.argmin(np.linalg.norm(eye.vertices - np.asarray(fp.position), axis=1)))
        return pose.eyes[side][j]
    return np.asarray(fp.position)
