"""The head as a glTF 2.0 binary (``.glb``): fapreview's face with one morph target per expression.

The file holds the head as the renderer draws it (:mod:`.scene`): the skin with its vertex colours
and the brow strips, the textured eyeballs, both dental arches with their gums and the tongue, one
mesh of seven primitives with fapreview's materials, and the front camera of fapreview's renders.
Each morph target is one expression as this face deforms it: the pose
:func:`~.quality.safe_pose` gives (what a render of it shows, clamps and all), stored as the
difference of every vertex position and normal from the neutral face.

Rotations are baked, not rigged: the jaw's turn, the eyeballs' (23-26) and the head's (48-50) are
stored as the vertex positions they produce, so a target at weight 1 is exactly fapreview's face
(to float32 precision), in any glTF viewer, with nothing to rig. Between weights 0 and 1 a viewer
blends positions linearly, so a turning part moves along the chord of its arc, not the arc. The
teeth, gums and tongue are hidden while the lips are closed (as the renderer hides them): the
neutral face holds each of them collapsed to a point inside the mouth, and a target with parted
lips moves them from there into place. Wrinkle shading (``wrinkles.py``) is a texture made per
pose, which morph weights cannot blend; it is not in the file.
"""

from __future__ import annotations

import io
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import __version__
from ..core.values import FapValues, as_dict
from .glb import ELEMENT_ARRAY_BUFFER, GlbBuilder
from .mesh import Head
from .pose import Pose
from .quality import safe_pose
from .rig import Rig
from .scene import FOV_DEGREES, MATERIALS, ZFAR, ZNEAR, Part, camera_pose, eyes_part, mouth_parts_shown, \
    rigid_parts, skin_part, tongue_part

#: The parts that are drawn only with the lips parted.
MOUTH_PARTS = ("teeth_upper", "gums_upper", "teeth_lower", "gums_lower", "tongue")
#: How rotations are stored, said in every file's ``asset.extras``.
ROTATIONS = ("baked: the jaw's, eyeballs' and head's rotations are the vertex positions they produce "
             "in each morph target (exact at weight 1; between weights, vertices move along the chord)")
#: glTF sampler filters (OpenGL's LINEAR and LINEAR_MIPMAP_LINEAR).
_LINEAR, _LINEAR_MIPMAP_LINEAR = 9729, 9987


@dataclass(frozen=True)
class MorphTarget:
    """One expression to store: its name (unique in the file), its FAP values, and what to say
    about it in the file (provenance)."""

    name: str
    values: Mapping[int, int]
    extras: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class WeightClip:
    """An animation of the morph weights: key times (seconds, increasing) and, per target named,
    its weight at each key (the other targets stay at 0)."""

    name: str
    times: tuple[float, ...]
    weights: Mapping[str, tuple[float, ...]]
    extras: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class HeadGlb:
    """A written file and, per target, what the face could not show as asked (the renderer's
    warnings for the same values)."""

    data: bytes
    notes: Mapping[str, tuple[str, ...]]


def head_parts(head: Head, pose: Pose, hidden_at: Mapping[str, np.ndarray] | None = None) -> list[Part]:
    """The file's seven primitives for a pose: skin (with brows), eyes, the arches and gums, the
    tongue. A mouth part the pose does not show is collapsed onto its point in ``hidden_at``
    (part name -> point; default: the centre of its own vertices)."""
    parts = [skin_part(head, pose)]
    eyes = eyes_part(head, pose)
    if eyes is not None:
        parts.append(eyes)
    mouth = rigid_parts(head, pose)
    tongue = tongue_part(head, pose)
    if tongue is not None:
        mouth.append(tongue)
    shown = mouth_parts_shown(pose)
    for part in mouth:
        if not shown:
            point = (hidden_at or {}).get(part.name, part.positions.mean(0))
            part = Part(part.name, np.broadcast_to(point, part.positions.shape).copy(), part.normals,
                        part.colors, part.uv, part.faces, part.material)
        parts.append(part)
    return parts


def posed(rig: Rig, values: FapValues) -> tuple[Pose, tuple[str, ...]]:
    """The pose a render of ``values`` draws and what it tells the reviewer (clamps, scaling)."""
    pose, notes = safe_pose(rig, as_dict(values))
    return pose, tuple(notes)


def build_head_glb(rig: Rig, targets: Sequence[MorphTarget], clips: Sequence[WeightClip] = (),
                   extras: Mapping[str, Any] | None = None, eye_texture: bytes | None = None) -> HeadGlb:
    """The ``.glb`` of ``rig``'s head with ``targets`` (names unique) and ``clips``.
    ``eye_texture`` is the PNG to embed (default: the head's own ``eye_texture.png``)."""
    names = [t.name for t in targets]
    if len(set(names)) != len(names):
        raise ValueError("morph target names must be unique")
    head = rig.head
    neutral_pose, _ = posed(rig, {})
    base = head_parts(head, neutral_pose)
    hidden_at = {p.name: p.positions[0] for p in base if p.name in MOUTH_PARTS}
    builder = GlbBuilder()
    texture = _eye_texture(builder, head, eye_texture)
    poses, notes = [], {}
    for t in targets:
        pose, said = posed(rig, t.values)
        poses.append(head_parts(head, pose, hidden_at))
        notes[t.name] = said
    materials = list(dict.fromkeys(p.material for p in base))
    primitives = [_primitive(builder, part, [p[i] for p in poses], texture, materials.index(part.material))
                  for i, part in enumerate(base)]
    mesh: dict[str, Any] = {"name": "fapreview head", "primitives": primitives}
    if targets:
        mesh["weights"] = [0.0] * len(targets)
        mesh["extras"] = {"targetNames": names, "fapreview": {
            t.name: {**t.extras, "values": _fap_dict(t.values),
                     **({"drawn_as": list(notes[t.name])} if notes[t.name] else {})} for t in targets}}
    gltf = builder.gltf
    gltf["asset"].update(_asset(head, extras))
    gltf["meshes"] = [mesh]
    gltf["materials"] = _materials(texture is not None, materials)
    gltf["nodes"] = [{"name": "head", "mesh": 0}, _camera_node(head)]
    gltf["cameras"] = [{"name": "fapreview front", "type": "perspective", "perspective": {
        "yfov": math.radians(FOV_DEGREES), "aspectRatio": 1.0, "znear": ZNEAR, "zfar": ZFAR}}]
    gltf["scenes"] = [{"name": "fapreview", "nodes": [0, 1]}]
    gltf["scene"] = 0
    if clips:
        gltf["animations"] = [_animation(builder, clip, names) for clip in clips]
    return HeadGlb(builder.glb(), notes)


# ------------------------------------------------------------------------------------ pieces
def _primitive(builder: GlbBuilder, base: Part, posed_parts: Sequence[Part], texture: int | None,
               material_index: int) -> dict[str, Any]:
    """One primitive: the neutral part's attributes and, per target, its position and normal
    differences (an accessor of zeros where the target leaves the part where it was)."""
    positions = base.positions.astype(np.float32)
    normals = _unit(base.normals).astype(np.float32)
    attributes = {"POSITION": builder.accessor(positions, bounds=True),
                  "NORMAL": builder.accessor(normals)}
    material = MATERIALS[base.material]
    if base.colors is not None:
        attributes["COLOR_0"] = builder.accessor(np.asarray(base.colors, np.uint8), normalized=True)
    if material.textured and texture is not None and base.uv is not None:
        uv = np.asarray(base.uv, np.float64).copy()
        uv[:, 1] = 1.0 - uv[:, 1]  # OpenGL's v runs up the image, glTF's down
        attributes["TEXCOORD_0"] = builder.accessor(uv.astype(np.float32))
    prim: dict[str, Any] = {
        "attributes": attributes,
        "indices": builder.accessor(base.faces.reshape(-1).astype(np.uint32), target=ELEMENT_ARRAY_BUFFER),
        "material": material_index,
    }
    targets = []
    for part in posed_parts:
        dp = part.positions - positions.astype(np.float64)
        dn = _unit(part.normals) - normals.astype(np.float64)
        targets.append({
            "POSITION": _delta(builder, dp, bounds=True),
            "NORMAL": _delta(builder, dn, bounds=False),
        })
    if targets:
        prim["targets"] = targets
    return prim


def _delta(builder: GlbBuilder, delta: np.ndarray, bounds: bool) -> int:
    d = delta.astype(np.float32)
    if not d.any():
        return builder.zeros(len(d), 3, bounds)
    return builder.accessor(d, bounds=bounds)


def _unit(n: np.ndarray) -> np.ndarray:
    """Unit normals (a degenerate vertex's zero normal becomes +z: glTF needs unit length)."""
    n = np.asarray(n, np.float64)
    length = np.linalg.norm(n, axis=1, keepdims=True)
    out = np.where(length > 1e-12, n / np.maximum(length, 1e-12), [0.0, 0.0, 1.0])
    return out


def _materials(textured: bool, used: Sequence[str]) -> list[dict[str, Any]]:
    """The ``materials`` array: the materials the primitives use, in that order."""
    out = []
    for name in used:
        m = MATERIALS[name]
        pbr: dict[str, Any] = {"baseColorFactor": list(m.base_color), "metallicFactor": 0.0,
                               "roughnessFactor": m.roughness}
        if m.textured and textured:
            pbr["baseColorTexture"] = {"index": 0}
        out.append({"name": name, "pbrMetallicRoughness": pbr})
    return out


def _eye_texture(builder: GlbBuilder, head: Head, png: bytes | None) -> int | None:
    """The eye texture as an embedded PNG (re-encoded as plain RGB, so that no colour-space chunk
    of the source reaches the file); the texture's index, None without one."""
    from PIL import Image

    if png is None:
        if head.eye_texture is None:
            return None
        with Image.open(head.eye_texture) as img:
            buf = io.BytesIO()
            img.convert("RGB").save(buf, format="PNG", optimize=False, compress_level=9)
            png = buf.getvalue()
    view = builder.view(png)
    builder.gltf["images"] = [{"name": "eye", "mimeType": "image/png", "bufferView": view}]
    builder.gltf["samplers"] = [{"magFilter": _LINEAR, "minFilter": _LINEAR_MIPMAP_LINEAR}]
    builder.gltf["textures"] = [{"source": 0, "sampler": 0}]
    return 0


def _camera_node(head: Head) -> dict[str, Any]:
    """fapreview's front camera as a node (translation and rotation)."""
    pose = camera_pose(head, "front")
    return {"name": "fapreview front camera", "camera": 0, "translation": [float(x) for x in pose[:3, 3]],
            "rotation": _quaternion(pose[:3, :3])}


def _quaternion(r: np.ndarray) -> list[float]:
    """The unit quaternion (x, y, z, w) of a rotation matrix."""
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2, r[2, 1] - r[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2, r[0, 2] - r[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2, r[1, 0] - r[0, 1])
    q = np.array([x, y, z, w])
    return [float(v) for v in q / np.linalg.norm(q)]


def _animation(builder: GlbBuilder, clip: WeightClip, names: Sequence[str]) -> dict[str, Any]:
    times = np.asarray(clip.times, np.float32)
    if len(times) == 0 or np.any(np.diff(times) <= 0) or times[0] < 0:
        raise ValueError(f"animation {clip.name!r}: key times must be increasing from 0")
    out = np.zeros((len(times), len(names)), np.float32)
    for name, weights in clip.weights.items():
        out[:, names.index(name)] = weights
    anim: dict[str, Any] = {
        "name": clip.name,
        "samplers": [{"input": builder.accessor(times, target=None, bounds=True),
                      "output": builder.accessor(out.reshape(-1), target=None), "interpolation": "LINEAR"}],
        "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}],
    }
    if clip.extras:
        anim["extras"] = dict(clip.extras)
    return anim


def _asset(head: Head, extras: Mapping[str, Any] | None) -> dict[str, Any]:
    source = head.document.get("source", {})
    licence = str(source.get("licence", "unknown"))
    return {"generator": f"fapreview {__version__}", "copyright": f"head: {licence}",
            "extras": {"fapreview": {**(extras or {}), "head": {"name": head.path.name, "licence": licence},
                                     "rotations": ROTATIONS,
                                     "hidden": "teeth, gums and tongue collapsed to a point while the "
                                               "lips are closed, as the renderer hides them",
                                     "not_exported": "wrinkle shading (a per-pose texture)"}}}


def _fap_dict(values: Mapping[int, int]) -> dict[str, int]:
    return {str(f): int(v) for f, v in sorted(as_dict(values).items()) if v}
