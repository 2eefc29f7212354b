"""What a picture of the posed head is made of: its parts, their materials, the camera and the
lights. No OpenGL here.

Why a module of its own: the renderer (:mod:`.render`) and the glTF export (:mod:`.gltf`) must
draw the same head, so that a face opened in Blender or three.js is the face the experts
approved. Both take the parts of a pose from here: the skin with the brow strips riding on it
(``brows.py``) and its per-vertex colours, the two eyeballs, the dental arches with their gums and
the tongue, each where the pose put it, with the teeth and the tongue shown only once the lips part
(:data:`~.pose.TEETH_SHOW_GAP`). The materials and the lights are fapreview's own, chosen by eye.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .brows import brow_strips, strip_vertices
from .mesh import Head, vertex_normals
from .pose import TEETH_SHOW_GAP, Pose
from .wrinkles import wrinkle_maps

#: Vertical field of view of the camera: narrow, like a portrait lens, so the face is not distorted.
FOV_DEGREES = 16.5
#: The camera's near and far planes (metres).
ZNEAR, ZFAR = 0.2, 2.0
BACKGROUND = (0.86, 0.87, 0.89)
#: The ambient light (linear RGB) and the directional lights: (colour, intensity, direction the
#: light shines along). A key light from above the face's right-front (shadows of brows, lids,
#: nasolabial folds), a weaker fill from the other side, and a little light from below for the lips.
AMBIENT = (0.18, 0.17, 0.17)
LIGHTS: tuple[tuple[tuple[float, float, float], float, tuple[float, float, float]], ...] = (
    ((1.0, 0.97, 0.92), 3.4, (0.45, -0.55, -0.70)),
    ((0.85, 0.9, 1.0), 1.3, (-0.6, -0.1, -0.8)),
    ((1.0, 1.0, 1.0), 0.5, (0.0, 0.6, -0.8)),
)


@dataclass(frozen=True)
class Material:
    """A metallic-roughness material (metallic 0) over the part's vertex colours or texture."""

    roughness: float
    base_color: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    #: the eyeballs' texture (the head's ``eye_texture.png``), when the head has one
    textured: bool = False


#: The skin's material also draws the brow strips and the tongue (one primitive in the renderer).
MATERIALS = {
    "skin": Material(0.62),
    "eyes": Material(0.25, textured=True),
    "eyes_plain": Material(0.3, base_color=(0.9, 0.9, 0.88, 1.0)),
    "teeth": Material(0.75),
    "gums": Material(0.5),
}


@dataclass(frozen=True, eq=False)
class Part:
    """One drawn piece of the posed head: vertices, unit normals, per-vertex colours (RGBA uint8,
    None for the textured eyes), texture coordinates (None where nothing samples them),
    triangles, and the name of its material in :data:`MATERIALS`."""

    name: str
    positions: np.ndarray  # (n, 3)
    normals: np.ndarray  # (n, 3)
    colors: np.ndarray | None  # (n, 4) uint8
    uv: np.ndarray | None  # (n, 2)
    faces: np.ndarray  # (m, 3)
    material: str


def mouth_parts_shown(pose: Pose) -> bool:
    """Whether the teeth, gums and tongue are drawn: through the hairline slit that a mesh's closed
    lips leave, teeth would show as a white line where the dark cavity shows, so they are drawn
    only once the lips part."""
    return pose.mouth_open > TEETH_SHOW_GAP


def skin_part(head: Head, pose: Pose, colors: np.ndarray | None = None) -> Part:
    """The skin (coloured by ``colors``, else the head's own colours) with the brow strips
    appended; its ``uv`` are the wrinkle texture's coordinates (``wrinkles.py``)."""
    uv_skin = wrinkle_maps(head).uv
    parts = [Part("skin", pose.skin, pose.normals, head.colors if colors is None else colors, uv_skin,
                  head.faces, "skin")]
    strips = brow_strips(head)
    if strips is not None:
        sv = strip_vertices(strips, head.faces, pose.skin, pose.normals)
        parts.append(Part("brows", sv, vertex_normals(sv, strips.faces), strips.colors,
                          uv_skin[head.faces[strips.tri, 0]], strips.faces, "skin"))
    return join("skin", parts)


def tongue_part(head: Head, pose: Pose) -> Part | None:
    """The tongue where the pose bent and turned it (None for a head without one); its ``uv``
    sample a white corner of the wrinkle texture."""
    if head.tongue is None or pose.tongue is None:
        return None
    t = head.tongue
    return Part("tongue", pose.tongue, vertex_normals(pose.tongue, t.faces), t.colors,
                np.zeros((len(t.vertices), 2)), t.faces, "skin")


def eyes_part(head: Head, pose: Pose) -> Part | None:
    """Both eyeballs as one part (None for a head without them); normals point away from each
    ball's centre."""
    if not head.eyes:
        return None
    parts = []
    for side, eye in head.eyes.items():
        verts = pose.eyes[side]
        normals = verts - (verts.max(0) + verts.min(0)) / 2
        normals = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
        uv = eye.uv if eye.uv is not None else np.zeros((len(verts), 2))
        parts.append(Part(f"eye_{side}", verts, normals, None, uv, eye.faces, "eyes"))
    return join("eyes", parts, "eyes" if head.eye_texture is not None else "eyes_plain")


def rigid_parts(head: Head, pose: Pose) -> list[Part]:
    """Each dental arch and its gums where the pose moved them (the upper with the head, the lower
    with the jaw), in the order upper teeth, upper gums, lower teeth, lower gums."""
    out = []
    for name, arch in head.teeth.items():
        tf = pose.teeth.get(name, np.eye(4))
        pieces = [(f"teeth_{name}", arch, "teeth")]
        if name in head.gums:
            pieces.append((f"gums_{name}", head.gums[name], "gums"))
        for part_name, piece, material in pieces:
            out.append(Part(part_name, piece.vertices @ tf[:3, :3].T + tf[:3, 3], piece.normals @ tf[:3, :3].T,
                            piece.colors, None, piece.faces, material))
    return out


def join(name: str, parts: Sequence[Part], material: str | None = None) -> Part:
    """Several parts as one (their triangles renumbered); colours and uv kept when every part
    has them."""
    offsets = np.cumsum([0] + [len(p.positions) for p in parts[:-1]])
    colors = [p.colors for p in parts if p.colors is not None]
    uv = [p.uv for p in parts if p.uv is not None]
    return Part(name, np.vstack([p.positions for p in parts]), np.vstack([p.normals for p in parts]),
                np.vstack(colors) if len(colors) == len(parts) else None,
                np.vstack(uv) if len(uv) == len(parts) else None, np.vstack([p.faces + o for p, o in zip(parts, offsets, strict=True)]),
                material or parts[0].material)


def camera_pose(head: Head, view: str) -> np.ndarray:
    """Camera-to-world matrix: looking at the face's centre, from the front or 35 degrees to the
    face's left (three-quarter)."""
    top = head.point("4.3")[1] if "4.3" in head.points else head.point("3.1")[1] + 0.02
    bottom = head.point("2.1")[1] if "2.1" in head.points else head.point("2.2")[1] - 0.04
    target = np.array([0.0, (top + bottom) / 2 + 0.005, head.point("3.5")[2] - 0.03])
    dist = 0.78
    yaw = 0.0 if view == "front" else math.radians(35)
    eye = target + dist * np.array([math.sin(yaw), 0.03, math.cos(yaw)])
    fwd = target - eye
    fwd /= np.linalg.norm(fwd)
    right = np.cross(fwd, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = right, up, -fwd, eye
    return pose
